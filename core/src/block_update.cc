#include "block_update.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

#include "octomap_keys.h"

namespace vantage::internal {
namespace {

constexpr int kTreeLevels = 16;  // OctoMap's depth: the root lies 16 levels above a voxel
// What a block holds, as a set: free marks, occupied marks, voxels without a mark (kNone alone: no
// mark at all).
constexpr std::uint8_t kFree = 1, kOccupied = 2, kNone = 4;

// What each block of the tree's grid (2^level voxels a side, aligned as the tree's nodes are)
// holds of the marks of the box: none, all free, all occupied (every voxel of it in the box) or a
// mix. Level 0 is the voxels themselves, read from the map.
class MarkPyramid {
 public:
  MarkPyramid(const KeyMap& map, const int lo[3], const int hi[3]) : map_(map) {
    for (int axis = 0; axis < 3; ++axis) lo_[axis] = lo[axis], hi_[axis] = hi[axis];
    for (int level = 1; level <= kTreeLevels; ++level) Build(level);
  }

  std::uint8_t Code(int level, const int block[3]) const {
    if (level == 0) return VoxelCode(block);
    const Level& at = levels_[level];
    std::size_t cell = 0, stride = 1;
    for (int axis = 0; axis < 3; ++axis) {
      const int i = block[axis] - at.lo[axis];
      if (i < 0 || i >= at.dims[axis]) return kNone;
      cell += std::size_t(i) * stride;
      stride *= std::size_t(at.dims[axis]);
    }
    return at.codes[cell];
  }

 private:
  // A voxel's code, from the map.
  std::uint8_t VoxelCode(const int key[3]) const {
    for (int axis = 0; axis < 3; ++axis) {
      if (key[axis] < lo_[axis] || key[axis] > hi_[axis]) return kNone;
    }
    return kCodeOfMark[map_.cells[map_.Cell(key)] & 3];
  }

  struct Level {
    int lo[3] = {}, dims[3] = {};
    std::vector<std::uint8_t> codes;  // x fastest
  };
  static constexpr std::uint8_t kCodeOfMark[4] = {kNone, kFree, kOccupied, kOccupied};

  // A level from the one below, in one pass over it: each block holds its children's codes, and a
  // block whose children reach past the grid below (the box's edge) voxels without a mark too.
  void Build(int level) {
    Level& at = levels_[level];
    int below_lo[3], below_hi[3];
    std::size_t cells = 1;
    for (int axis = 0; axis < 3; ++axis) {
      below_lo[axis] = lo_[axis] >> (level - 1);
      below_hi[axis] = hi_[axis] >> (level - 1);
      at.lo[axis] = below_lo[axis] >> 1;
      at.dims[axis] = (below_hi[axis] >> 1) - at.lo[axis] + 1;
      cells *= std::size_t(at.dims[axis]);
    }
    at.codes.assign(cells, 0);
    const std::size_t plane = std::size_t(at.dims[0]) * std::size_t(at.dims[1]);
    const int width = below_hi[0] - below_lo[0] + 1;
    const int shift = below_lo[0] & 1;  // the first child's place in its block along x
    for (int z = below_lo[2]; z <= below_hi[2]; ++z) {
      for (int y = below_lo[1]; y <= below_hi[1]; ++y) {
        std::uint8_t* out = &at.codes[std::size_t((z >> 1) - at.lo[2]) * plane +
                                      std::size_t((y >> 1) - at.lo[1]) * std::size_t(at.dims[0])];
        if (level == 1) {
          const int first[3] = {below_lo[0], y, z};
          const std::uint8_t* marks = &map_.cells[map_.Cell(first)];
          for (int x = 0; x < width; ++x) out[(x + shift) >> 1] |= kCodeOfMark[marks[x] & 3];
        } else {
          const Level& below = levels_[level - 1];
          const std::uint8_t* codes =
              &below.codes[std::size_t(z - below.lo[2]) * std::size_t(below.dims[0]) *
                               std::size_t(below.dims[1]) +
                           std::size_t(y - below.lo[1]) * std::size_t(below.dims[0])];
          for (int x = 0; x < width; ++x) out[(x + shift) >> 1] |= codes[x];
        }
      }
    }
    for (int axis = 0; axis < 3; ++axis) {
      if ((below_lo[axis] & 1) != 0) AddNoneToSlab(&at, axis, 0);
      if ((below_hi[axis] & 1) == 0) AddNoneToSlab(&at, axis, at.dims[axis] - 1);
    }
  }

  // Every block of `at` whose index along `axis` is `index` holds voxels without a mark.
  static void AddNoneToSlab(Level* at, int axis, int index) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    int cell[3];
    cell[axis] = index;
    for (cell[b] = 0; cell[b] < at->dims[b]; ++cell[b]) {
      for (cell[a] = 0; cell[a] < at->dims[a]; ++cell[a]) {
        at->codes[std::size_t(cell[0]) +
                  std::size_t(at->dims[0]) *
                      (std::size_t(cell[1]) + std::size_t(at->dims[1]) * std::size_t(cell[2]))] |=
            kNone;
      }
    }
  }

  const KeyMap& map_;
  int lo_[3], hi_[3];
  Level levels_[kTreeLevels + 1];
};

// The descent: each node whose block holds marks is visited once, from the root down.
class BlockUpdater {
 public:
  BlockUpdater(octomap::OcTree* tree, const CellUpdate& update, const MarkPyramid& pyramid)
      : tree_(tree), update_(update), pyramid_(pyramid) {}

  // `node`'s block (at `level`) holds marks (`code`); `fresh`: the node was just made for them.
  void Visit(octomap::OcTreeNode* node, bool fresh, int level, const int block[3],
             std::uint8_t code) {
    const bool uniform = code == kFree || code == kOccupied;
    if (uniform && !tree_->nodeHasChildren(node)) {
      // One value for the block, before and after: one node's update.
      const float now = fresh ? 0.0f : node->getLogOdds();
      const std::optional<float> change = update_.ChangeFor(!fresh, now, code == kOccupied);
      if (!change) {
        if (fresh) throw std::logic_error("a voxel not in the tree kept its value");
        return;
      }
      const float next = update_.Updated(now, *change);
      node->setLogOdds(next);
      SetCells(level, block, next);
      return;
    }
    // A mix (level > 0: a voxel is never one), or finer nodes under a uniform block. A pruned node
    // that only free marks reach, where a free mark changes nothing (clamped, or a surface kept),
    // stays as it is: updateNode's early abort for each of them. Another pruned node is expanded,
    // as updateNode expands it, and pruned again below if its children allow.
    if (!fresh && !tree_->nodeHasChildren(node)) {
      if ((code & kOccupied) == 0 && !update_.ChangeFor(true, node->getLogOdds(), false)) return;
      tree_->expandNode(node);
    }
    for (unsigned child = 0; child < 8; ++child) {
      const int child_block[3] = {2 * block[0] + int(child & 1),
                                  2 * block[1] + int((child >> 1) & 1),
                                  2 * block[2] + int((child >> 2) & 1)};
      const std::uint8_t child_code = pyramid_.Code(level - 1, child_block);
      if (child_code == kNone) continue;
      const bool exists = tree_->nodeChildExists(node, child);
      octomap::OcTreeNode* next =
          exists ? tree_->getNodeChild(node, child) : tree_->createNodeChild(node, child);
      Visit(next, !exists, level - 1, child_block, child_code);
    }
    if (!tree_->pruneNode(node)) node->updateOccupancyChildren();
  }

 private:
  // The kept snapshot's voxels of a block all hold `log_odds` now (a voxel by itself: Set marks
  // less stale than a one-voxel box).
  void SetCells(int level, const int block[3], float log_odds) const {
    WorkspaceCells* cells = update_.cells();
    if (cells == nullptr) return;
    if (level == 0) {
      cells->Set(
          VoxelKey(std::uint16_t(block[0]), std::uint16_t(block[1]), std::uint16_t(block[2])),
          log_odds);
      return;
    }
    KeyBox box;
    for (int axis = 0; axis < 3; ++axis) {
      box.min[axis] = std::uint16_t(block[axis] << level);
      box.max[axis] = std::uint16_t(((block[axis] + 1) << level) - 1);
    }
    cells->SetBox(box, log_odds);
  }

  octomap::OcTree* tree_;
  const CellUpdate& update_;
  const MarkPyramid& pyramid_;
};

// OctoMap makes a tree's root only in updateNode: an empty tree's first marked voxel is updated
// through it (its path's nodes set as updateNode sets them), and its mark cleared. False when the
// box holds no mark.
bool UpdateFirstVoxel(octomap::OcTree* tree, const CellUpdate& update, const KeyMap& map,
                      const int lo[3], const int hi[3]) {
  int key[3];
  for (key[2] = lo[2]; key[2] <= hi[2]; ++key[2]) {
    for (key[1] = lo[1]; key[1] <= hi[1]; ++key[1]) {
      for (key[0] = lo[0]; key[0] <= hi[0]; ++key[0]) {
        std::uint8_t& mark = map.cells[map.Cell(key)];
        if (mark == 0) continue;
        const bool occupied = (mark & 2) != 0;
        mark = 0;
        const float change = *update.ChangeFor(/*in_tree=*/false, 0.0f, occupied);
        const octomap::OcTreeKey octomap_key(key[0], key[1], key[2]);
        tree->updateNode(octomap_key, change, /*lazy_eval=*/false);
        if (update.cells() != nullptr) {
          update.cells()->Set(FromOctomap(octomap_key), update.Updated(0.0f, change));
        }
        return true;
      }
    }
  }
  return false;
}

}  // namespace

void ApplyMarksByBlock(octomap::OcTree* tree, const CellUpdate& update, const KeyMap& map,
                       const int lo[3], const int hi[3]) {
  if (tree->getTreeDepth() != unsigned(kTreeLevels)) {
    throw std::logic_error("ApplyMarksByBlock: the tree is not 16 levels deep");
  }
  if (tree->getRoot() == nullptr && !UpdateFirstVoxel(tree, update, map, lo, hi)) return;
  const MarkPyramid pyramid(map, lo, hi);
  const int root_block[3] = {0, 0, 0};
  const std::uint8_t code = pyramid.Code(kTreeLevels, root_block);
  if (code == kNone) return;
  BlockUpdater(tree, update, pyramid)
      .Visit(tree->getRoot(), /*fresh=*/false, kTreeLevels, root_block, code);
}

}  // namespace vantage::internal
