// One scan's update of one voxel (scan_integration.cc's dense and plain paths share it).
#pragma once

#include <octomap/OcTree.h>

#include <algorithm>
#include <cstdint>
#include <optional>

#include "octomap_keys.h"
#include "vantage/partial_model.h"
#include "vantage/workspace_grid.h"

namespace vantage::internal {

class CellUpdate;

// Voxels a free mark leaves as they are (CellUpdate::ChangeFor has no change for them: clamped
// free, or occupied ones the surface rule keeps), by the model's kept snapshot: the dense
// integration need not mark them, whatever rays pass.
struct SettledVoxels {
  const WorkspaceCells* cells = nullptr;  // none: no voxel is known to be settled
  const CellUpdate* update = nullptr;
  bool operator()(const int key[3]) const;
};

// One scan's update of one voxel, by the model's surface rule (each voxel is updated once a scan,
// occupied winning, before this is called). A voxel is found by one descent of the tree; a leaf at
// full depth is updated in place, as updateNode's own descent would (OctoMap's updateNodeLogOdds:
// add, then clamp); anything else (a voxel not in the tree, or inside a pruned node) goes through
// updateNode. updateNode's early abort (a voxel clamped where the update pushes it) is kept, so
// the tree comes out leaf for leaf the same, at one descent a voxel where updateNode took two and
// the surface rule's look a third. A model's kept snapshot (`cells`, or null) gets each new value.
class CellUpdate {
 public:
  CellUpdate(octomap::OcTree* tree, const PartialModelConfig& config, WorkspaceCells* cells)
      : tree_(tree),
        cells_(cells),
        keep_surfaces_(config.surface_update == SurfaceUpdate::kKeep),
        occupied_above_(float(octomap::logodds(config.band.unknown_max))),
        hit_(tree->getProbHitLog()),
        miss_(tree->getProbMissLog()),
        clamp_min_(tree->getClampingThresMinLog()),
        clamp_max_(tree->getClampingThresMaxLog()) {}

  void operator()(const octomap::OcTreeKey& key, bool occupied) const {
    const Found found = Find(key);
    const float now = found.node != nullptr ? found.node->getLogOdds() : 0.0f;
    const std::optional<float> change = ChangeFor(found.node != nullptr, now, occupied);
    if (!change) return;
    const octomap::OcTreeNode* leaf = nullptr;
    if (found.full_depth) {
      found.node->setLogOdds(Updated(now, *change));
      leaf = found.node;
    } else {
      // Lazily: the leaf is returned, not a node pruned above it.
      leaf = tree_->updateNode(key, *change, /*lazy_eval=*/true);
    }
    if (cells_ != nullptr) cells_->Set(FromOctomap(key), leaf->getLogOdds());
  }

  // The log-odds change this scan's mark (occupied, or free) makes to a voxel that holds `now`
  // (in_tree false: the tree does not hold it, and now is 0), or none where it stays as it is: the
  // surface rule's free update of an occupied voxel, and updateNode's early abort (a voxel clamped
  // where the update pushes it).
  std::optional<float> ChangeFor(bool in_tree, float now, bool occupied) const {
    float change = occupied ? hit_ : miss_;
    if (keep_surfaces_) {
      // A hit is the surface: misses before it (rays that passed the voxel's corner) are dropped.
      if (occupied) change = hit_ + std::max(0.0f, -now);
      if (!occupied && in_tree && now > occupied_above_) return std::nullopt;
    }
    if (in_tree && ((change >= 0 && now >= clamp_max_) || (change <= 0 && now <= clamp_min_))) {
      return std::nullopt;
    }
    return change;
  }
  // `now` changed by `change`, clamped: OctoMap's updateNodeLogOdds (add, then clamp).
  float Updated(float now, float change) const {
    const float next = now + change;
    return next < clamp_min_ ? clamp_min_ : next > clamp_max_ ? clamp_max_ : next;
  }

  bool keeps_surfaces() const { return keep_surfaces_; }
  // The voxels a free mark leaves as they are, by the kept snapshot.
  SettledVoxels settled() const { return {cells_, this}; }
  bool keeps_cells() const { return cells_ != nullptr; }
  WorkspaceCells* cells() const { return cells_; }

 private:
  // What OcTree::search(key) finds (the leaf, a pruned node holding it, or none), and whether it is
  // a leaf at full depth.
  struct Found {
    octomap::OcTreeNode* node = nullptr;
    bool full_depth = false;
  };

  Found Find(const octomap::OcTreeKey& key) const {
    octomap::OcTreeNode* node = tree_->getRoot();
    if (node == nullptr) return {};
    for (int level = int(tree_->getTreeDepth()) - 1; level >= 0; --level) {
      const unsigned child = octomap::computeChildIdx(key, level);
      if (!tree_->nodeChildExists(node, child)) {
        if (tree_->nodeHasChildren(node)) return {};
        return {node, false};  // pruned: the voxel is inside it
      }
      node = tree_->getNodeChild(node, child);
    }
    return {node, true};
  }

  octomap::OcTree* tree_;
  WorkspaceCells* cells_;
  bool keep_surfaces_;
  float occupied_above_;  // log-odds of the band's top: above it a voxel is occupied
  float hit_, miss_;
  float clamp_min_, clamp_max_;
};

inline bool SettledVoxels::operator()(const int key[3]) const {
  if (cells == nullptr || update == nullptr) return false;
  const std::optional<float> log_odds =
      cells->LogOdds(VoxelKey{std::uint16_t(key[0]), std::uint16_t(key[1]), std::uint16_t(key[2])});
  // 0: unmeasured (or measured at 0, which a free mark changes).
  return log_odds && *log_odds != 0.0f && !update->ChangeFor(true, *log_odds, false);
}

}  // namespace vantage::internal
