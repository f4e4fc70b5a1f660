// The partial model itself: construction, copies, voxel queries and Stats. Its configuration
// checks are in model_config.cc, its files in model_io.cc, its scans in scan_integration.cc.
#include "vantage/partial_model.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "model_internal.h"
#include "neighbourhood.h"
#include "octomap_keys.h"
#include "vantage/workspace_grid.h"

namespace vantage {

using internal::Describe;
using internal::FromOctomap;
using internal::ToOctomap;

PartialModel::PartialModel(PartialModelConfig config, std::unique_ptr<octomap::OcTree> tree)
    : config_(std::move(config)), tree_(std::move(tree)) {
  ApplyConfigToTree();
}

void PartialModel::ApplyConfigToTree() {
  tree_->setProbHit(config_.prob_hit);
  tree_->setProbMiss(config_.prob_miss);
  tree_->setClampingThresMin(config_.clamp_min);
  tree_->setClampingThresMax(config_.clamp_max);
  // Workspace voxels are those whose centres lie in the box. The box is validated to lie in the
  // addressable range and to hold a voxel centre on each axis, so the keys exist and min <= max.
  const double half = 0.5 * config_.resolution;
  for (int axis = 0; axis < 3; ++axis) {
    workspace_keys_.min[axis] = tree_->coordToKey(config_.workspace.min[axis] + half);
    workspace_keys_.max[axis] = tree_->coordToKey(config_.workspace.max[axis] - half);
  }
}

StatusOr<PartialModel> PartialModel::Create(const PartialModelConfig& config) {
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(config));
  return PartialModel(config, std::make_unique<octomap::OcTree>(config.resolution));
}

PartialModel::PartialModel(const PartialModel& other)
    : config_(other.config_),
      tree_(std::make_unique<octomap::OcTree>(*other.tree_)),
      workspace_keys_(other.workspace_keys_),
      scans_(other.scans_),
      workspace_reached_(other.workspace_reached_),
      snapshot_(other.snapshot_) {}

PartialModel& PartialModel::operator=(const PartialModel& other) {
  if (this != &other) *this = PartialModel(other);
  return *this;
}

PartialModel::PartialModel(PartialModel&&) noexcept = default;
PartialModel& PartialModel::operator=(PartialModel&&) noexcept = default;
PartialModel::~PartialModel() = default;

Box PartialModel::WorkspaceBounds() const {
  const Vec3 half = Vec3::Constant(0.5 * config_.resolution);
  return Box{CenterOf(workspace_keys_.min) - half, CenterOf(workspace_keys_.max) + half};
}

bool PartialModel::HasMeasurements() const { return tree_->getRoot() != nullptr; }

std::size_t PartialModel::MemoryBytes() const { return tree_->memoryUsage(); }

Status PartialModel::SetProbability(const VoxelKey& key, double probability) {
  if (!(probability > 0.0 && probability < 1.0)) {
    return Status::InvalidArgument("probability must be in (0, 1), got " + Describe(probability));
  }
  const double clamped = std::clamp(probability, config_.clamp_min, config_.clamp_max);
  const octomap::OcTreeNode* node =
      tree_->setNodeValue(ToOctomap(key), float(octomap::logodds(clamped)), /*lazy_eval=*/false);
  if (WorkspaceCells* cells = WritableSnapshot()) cells->Set(key, node->getLogOdds());
  return Status::Ok();
}

std::optional<VoxelKey> PartialModel::KeyOf(const Vec3& point) const {
  octomap::OcTreeKey key;
  if (!point.allFinite() || !tree_->coordToKeyChecked(point.x(), point.y(), point.z(), key)) {
    return std::nullopt;
  }
  return FromOctomap(key);
}

Vec3 PartialModel::CenterOf(const VoxelKey& key) const {
  return Vec3(tree_->keyToCoord(key[0]), tree_->keyToCoord(key[1]), tree_->keyToCoord(key[2]));
}

bool PartialModel::IsMeasured(const VoxelKey& key) const {
  return tree_->search(ToOctomap(key)) != nullptr;
}

float PartialModel::LogOdds(const VoxelKey& key) const {
  const octomap::OcTreeNode* node = tree_->search(ToOctomap(key));
  return node == nullptr ? 0.0f : node->getLogOdds();
}

double PartialModel::Probability(const VoxelKey& key) const {
  return octomap::probability(LogOdds(key));
}

VoxelClass PartialModel::Classify(const VoxelKey& key) const {
  return config_.band.Classify(Probability(key));
}

namespace {

// Class of the face-neighbours of `key` in the tree; beyond the key range counts as unknown.
auto TreeNeighbourClass(const PartialModel& model, const VoxelKey& key) {
  return [&model, key](int face) {
    VoxelKey neighbour = key;
    for (int axis = 0; axis < 3; ++axis) {
      const int value = int(key[axis]) + internal::kFaceOffsets[face][axis];
      if (value < 0 || value > 0xFFFF) return VoxelClass::kUnknown;
      neighbour[axis] = static_cast<std::uint16_t>(value);
    }
    return model.Classify(neighbour);
  };
}

}  // namespace

bool PartialModel::IsVisibleUnknown(const VoxelKey& key) const {
  return internal::IsVisibleUnknown(Classify(key), TreeNeighbourClass(*this, key));
}

bool PartialModel::IsFrontierUnknown(const VoxelKey& key) const {
  return internal::IsFrontierUnknown(Classify(key), TreeNeighbourClass(*this, key));
}

std::optional<Vec3> PartialModel::Normal(const VoxelKey& key) const {
  return internal::FreeSpaceNormal(Classify(key), TreeNeighbourClass(*this, key));
}

namespace {

template <typename Predicate>
std::vector<VoxelKey> WorkspaceKeysWhere(const WorkspaceGrid& grid, const Predicate& keep) {
  std::vector<VoxelKey> keys;
  grid.ForEachWorkspaceIndex([&](std::uint32_t index) {
    if (keep(index)) keys.push_back(grid.KeyAt(index));
  });
  return keys;
}

}  // namespace

std::vector<VoxelKey> PartialModel::VoxelsOfClass(VoxelClass voxel_class) const {
  const WorkspaceGrid grid(*this);
  return WorkspaceKeysWhere(grid, [&](std::uint32_t i) { return grid.Class(i) == voxel_class; });
}

std::vector<VoxelKey> PartialModel::VisibleUnknownVoxels() const {
  const WorkspaceGrid grid(*this);
  return WorkspaceKeysWhere(grid, [&](std::uint32_t i) { return grid.IsVisibleUnknown(i); });
}

std::vector<VoxelKey> PartialModel::FrontierUnknownVoxels() const {
  const WorkspaceGrid grid(*this);
  return WorkspaceKeysWhere(grid, [&](std::uint32_t i) { return grid.IsFrontierUnknown(i); });
}

bool PartialModel::RayKeys(const Vec3& from, const Vec3& to, std::vector<VoxelKey>* keys) const {
  keys->clear();
  // OctoMap's KeyRay allocates and fills room for 100000 keys when made: one per thread, not per
  // ray (computeRayKeys resets it).
  thread_local octomap::KeyRay ray;
  const octomap::point3d a = ToOctomap(from);
  const octomap::point3d b = ToOctomap(to);
  if (!tree_->computeRayKeys(a, b, ray)) return false;
  for (const octomap::OcTreeKey& key : ray) keys->push_back(FromOctomap(key));
  // computeRayKeys stops before the end voxel; the segment ends inside it, so it is traversed.
  octomap::OcTreeKey end_key;
  if (!tree_->coordToKeyChecked(b, end_key)) return false;
  if (keys->empty() || !(keys->back() == FromOctomap(end_key)))
    keys->push_back(FromOctomap(end_key));
  return true;
}

void PartialModel::ForEachLeaf(const KeyBox& box,
                               const std::function<void(const KeyBox&, float)>& fn) const {
  const double res = config_.resolution;
  for (auto it = tree_->begin_leafs_bbx(ToOctomap(box.min), ToOctomap(box.max)),
            end = tree_->end_leafs_bbx();
       it != end; ++it) {
    // Keys of the leaf's first and last voxel, from centres half a voxel inside its faces.
    const octomap::point3d centre = it.getCoordinate();
    const double half_inner = 0.5 * (it.getSize() - res);
    KeyBox extent;
    bool overlaps = true;
    for (int axis = 0; axis < 3; ++axis) {
      const std::uint16_t lo = tree_->coordToKey(centre(axis) - half_inner);
      const std::uint16_t hi = tree_->coordToKey(centre(axis) + half_inner);
      extent.min[axis] = std::max(lo, box.min[axis]);
      extent.max[axis] = std::min(hi, box.max[axis]);
      overlaps = overlaps && extent.min[axis] <= extent.max[axis];
    }
    if (overlaps) fn(extent, it->getLogOdds());
  }
}

void PartialModel::KeepSnapshot() {
  if (snapshot_ == nullptr) snapshot_ = std::make_shared<WorkspaceCells>(*this);
}

std::shared_ptr<const WorkspaceCells> PartialModel::SnapshotCells() const {
  if (snapshot_ != nullptr) return snapshot_;
  return std::make_shared<const WorkspaceCells>(*this);
}

WorkspaceCells* PartialModel::WritableSnapshot() {
  if (snapshot_ == nullptr) return nullptr;
  // Only this model holds the cells when the count is 1, and no snapshot can be taken while a
  // scan runs (Integrate is not const).
  if (snapshot_.use_count() > 1) {
    snapshot_ = std::make_shared<WorkspaceCells>(*snapshot_);
  } else {
    // A reader on another thread (a plan past PlanRequest::model_released) may have just let go:
    // its reads come before the writes (use_count's load is relaxed; the release is acq_rel).
    std::atomic_thread_fence(std::memory_order_acquire);
  }
  return snapshot_.get();
}

std::uint64_t PartialModel::KeptSnapshotBytes() const {
  return snapshot_ == nullptr ? 0 : snapshot_->bytes();
}

std::uint64_t PartialModel::SnapshotCopyBytes() const {
  return snapshot_ != nullptr && snapshot_.use_count() > 1 ? snapshot_->bytes() : 0;
}

std::uint64_t PartialModel::SnapshotBytesFor(const PartialModelConfig& config) {
  return WorkspaceCells::BytesFor(internal::WorkspaceKeys(config));
}

ModelStats PartialModel::Stats() const {
  ModelStats stats;
  const WorkspaceCells::ClassCounts counts = SnapshotCells()->Counts();
  stats.occupied = counts.occupied;
  stats.free = counts.free;
  stats.unknown = counts.unknown;
  stats.visible_unknown = counts.visible_unknown;
  stats.frontier_unknown = counts.frontier_unknown;
  stats.workspace_voxels = workspace_keys_.VoxelCount();
  stats.tree_nodes = tree_->size();
  stats.tree_leaves = tree_->getNumLeafNodes();
  stats.memory_bytes = tree_->memoryUsage();
  stats.scans = scans_;
  return stats;
}

}  // namespace vantage
