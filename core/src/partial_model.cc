#include "vantage/partial_model.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <istream>
#include <ostream>
#include <sstream>

#include "neighbourhood.h"
#include "simd/ray_walker.h"
#include "vantage/thread_pool.h"
#include "vantage/workspace_grid.h"

namespace vantage {
namespace {

// Keys cross to and from OctoMap here and nowhere else.
octomap::OcTreeKey ToOctomap(const VoxelKey& key) { return {key[0], key[1], key[2]}; }
VoxelKey FromOctomap(const octomap::OcTreeKey& key) { return {key[0], key[1], key[2]}; }

std::string Describe(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

Status CheckRange(const std::string& field, double value, double lo, double hi, bool lo_open) {
  const bool below = lo_open ? !(value > lo) : !(value >= lo);
  if (!std::isfinite(value) || below || value > hi) {
    return Status::InvalidArgument(field + " must be in " + (lo_open ? "(" : "[") + Describe(lo) +
                                   ", " + Describe(hi) + "], got " + Describe(value));
  }
  return Status::Ok();
}

}  // namespace

Status ValidateModelConfig(const PartialModelConfig& config) {
  VANTAGE_RETURN_IF_ERROR(CheckRange("model.resolution", config.resolution, 0.0, 10.0, true));
  VANTAGE_RETURN_IF_ERROR(ValidateBox(config.workspace, "model.workspace"));
  VANTAGE_RETURN_IF_ERROR(CheckRange("model.prob_hit", config.prob_hit, 0.5, 1.0, true));
  if (config.prob_hit >= 1.0) {
    return Status::InvalidArgument("model.prob_hit must be < 1, got " + Describe(config.prob_hit));
  }
  VANTAGE_RETURN_IF_ERROR(CheckRange("model.prob_miss", config.prob_miss, 0.0, 0.5, true));
  if (config.prob_miss >= 0.5) {
    return Status::InvalidArgument("model.prob_miss must be < 0.5, got " +
                                   Describe(config.prob_miss));
  }
  VANTAGE_RETURN_IF_ERROR(CheckRange("model.clamp_min", config.clamp_min, 0.0, 0.5, true));
  VANTAGE_RETURN_IF_ERROR(CheckRange("model.clamp_max", config.clamp_max, 0.5, 1.0, false));
  if (config.clamp_max >= 1.0) {
    return Status::InvalidArgument("model.clamp_max must be < 1, got " +
                                   Describe(config.clamp_max));
  }
  VANTAGE_RETURN_IF_ERROR(
      CheckRange("model.band.unknown_min", config.band.unknown_min, 0.0, 0.5, false));
  VANTAGE_RETURN_IF_ERROR(
      CheckRange("model.band.unknown_max", config.band.unknown_max, 0.5, 1.0, false));
  // The addressable range of a 16-level tree is +-32768 voxels around the origin.
  const double half_range = config.resolution * 32000.0;
  const Vec3 limit = Vec3::Constant(half_range);
  if ((config.workspace.min.array() <= -limit.array()).any() ||
      (config.workspace.max.array() >= limit.array()).any()) {
    return Status::InvalidArgument("model.workspace must lie within +-" + Describe(half_range) +
                                   " m at resolution " + Describe(config.resolution));
  }
  if ((config.workspace.Size().array() < config.resolution).any()) {
    return Status::InvalidArgument("model.workspace must be at least one voxel (" +
                                   Describe(config.resolution) + " m) on each side");
  }
  const Vec3 size = config.workspace.Size() / config.resolution;
  const double voxels = (size.array() + 1.0).prod();
  if (voxels > 256.0 * 256.0 * 256.0) {
    return Status::InvalidArgument("model.workspace holds " + Describe(voxels) +
                                   " voxels at this resolution; at most 256^3 are allowed");
  }
  return Status::Ok();
}

StatusOr<ModelFormat> ModelFormatFromName(const std::string& name) {
  if (name == "bt" || name == ".bt") return ModelFormat::kBinary;
  if (name == "ot" || name == ".ot") return ModelFormat::kFull;
  return Status::InvalidArgument("format must be one of: bt, ot; got '" + name + "'");
}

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

StatusOr<PartialModel> PartialModel::Load(std::istream& in, ModelFormat format,
                                          PartialModelConfig config) {
  std::unique_ptr<octomap::OcTree> tree;
  if (format == ModelFormat::kBinary) {
    tree = std::make_unique<octomap::OcTree>(0.1);
    if (!tree->readBinary(in)) {
      return Status::InvalidArgument("model data is not a valid OctoMap .bt stream");
    }
  } else {
    std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(in));
    auto* as_occupancy = dynamic_cast<octomap::OcTree*>(read.get());
    if (as_occupancy == nullptr) {
      return Status::InvalidArgument("model data is not a valid OctoMap .ot stream of an OcTree");
    }
    read.release();
    tree.reset(as_occupancy);
  }
  config.resolution = tree->getResolution();
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(config));
  return PartialModel(config, std::move(tree));
}

PartialModel::PartialModel(const PartialModel& other)
    : config_(other.config_),
      tree_(std::make_unique<octomap::OcTree>(*other.tree_)),
      workspace_keys_(other.workspace_keys_),
      scans_(other.scans_) {}

PartialModel& PartialModel::operator=(const PartialModel& other) {
  if (this != &other) *this = PartialModel(other);
  return *this;
}

PartialModel::PartialModel(PartialModel&&) noexcept = default;
PartialModel& PartialModel::operator=(PartialModel&&) noexcept = default;
PartialModel::~PartialModel() = default;

namespace {

// The dense path of Integrate; false when the scan's box is too large for it.
bool IntegrateDense(octomap::OcTree* tree, const std::vector<octomap::point3d>& ends,
                    const std::vector<bool>& hits, const octomap::point3d& origin,
                    const IntegrationOptions& options) {
  // The key box of every ray (a ray's keys lie between its end keys), one voxel of slack for the
  // DDA's rounding.
  int lo[3], hi[3];
  for (int axis = 0; axis < 3; ++axis) lo[axis] = hi[axis] = tree->coordToKey(origin(axis));
  for (const octomap::point3d& end : ends) {
    for (int axis = 0; axis < 3; ++axis) {
      const int key = tree->coordToKey(end(axis));
      lo[axis] = std::min(lo[axis], key);
      hi[axis] = std::max(hi[axis], key);
    }
  }
  std::int64_t dims[3];
  std::uint64_t cells = 1;
  for (int axis = 0; axis < 3; ++axis) {
    lo[axis] -= 1;
    hi[axis] += 1;
    dims[axis] = hi[axis] - lo[axis] + 1;
    cells *= std::uint64_t(dims[axis]);
  }
  if (cells > options.max_dense_voxels) return false;
  // 1 = traversed (free), 2 = end point (occupied). Bytes set with relaxed atomic stores: each
  // thread only ever sets bits, and the reading happens after the loop's join.
  std::vector<std::uint8_t> marks(cells, 0);
  internal::KeyMap map{marks.data(),
                       {lo[0], lo[1], lo[2]},
                       {dims[0], dims[1], dims[2]},
                       {1, dims[0], dims[0] * dims[1]}};
  constexpr std::size_t kChunk = 1024;
  const std::size_t chunks = (ends.size() + kChunk - 1) / kChunk;
  const internal::RayWalker& walker = internal::WalkerFor(options.walk);
  const auto run_chunk = [&](std::size_t chunk, std::size_t) {
    const std::size_t begin = chunk * kChunk;
    const std::size_t end = std::min(ends.size(), begin + kChunk);
    walker.MarkRayKeys(origin, ends.data() + begin, end - begin, tree->getResolution(), map);
    for (std::size_t i = begin; i < end; ++i) {
      octomap::OcTreeKey key;
      if (hits[i] && tree->coordToKeyChecked(ends[i], key)) {
        const int end_key[3] = {key[0], key[1], key[2]};
        internal::MarkCell(marks.data(), map.Cell(end_key), 2);
      }
    }
  };
  if (options.pool != nullptr) {
    options.pool->ParallelFor(chunks, run_chunk);
  } else {
    for (std::size_t chunk = 0; chunk < chunks; ++chunk) run_chunk(chunk, 0);
  }
  // One update per voxel, occupied winning over free; inner nodes once at the end.
  octomap::OcTreeKey key;
  std::size_t cell = 0;
  for (int z = lo[2]; z <= hi[2]; ++z) {
    key[2] = octomap::key_type(z);
    for (int y = lo[1]; y <= hi[1]; ++y) {
      key[1] = octomap::key_type(y);
      for (int x = lo[0]; x <= hi[0]; ++x, ++cell) {
        if (marks[cell] == 0) continue;
        key[0] = octomap::key_type(x);
        tree->updateNode(key, (marks[cell] & 2) != 0, /*lazy_eval=*/true);
      }
    }
  }
  tree->updateInnerOccupancy();
  tree->prune();
  return true;
}

}  // namespace

StatusOr<IntegrationStats> PartialModel::Integrate(const std::vector<Vec3>& points_world,
                                                   const Vec3& sensor_origin, double max_range,
                                                   const IntegrationOptions& options) {
  VANTAGE_RETURN_IF_ERROR(ValidateFinite(sensor_origin, "sensor_origin"));
  if (std::isnan(max_range)) return Status::InvalidArgument("max_range must not be NaN");
  // Stay clear of the addressable range's edge so every ray's keys exist.
  const double limit = config_.resolution * 32000.0;
  if ((sensor_origin.array().abs() >= limit).any()) {
    return Status::InvalidArgument("sensor_origin lies outside the map's range of +-" +
                                   Describe(limit) + " m");
  }
  IntegrationStats stats;
  stats.points = points_world.size();
  octomap::Pointcloud cloud;
  cloud.reserve(points_world.size());
  for (std::size_t i = 0; i < points_world.size(); ++i) {
    const Vec3& p = points_world[i];
    if (!p.allFinite()) {
      return Status::InvalidArgument("points[" + std::to_string(i) + "] is not finite");
    }
    if ((p.array().abs() >= limit).any()) {
      return Status::InvalidArgument("points[" + std::to_string(i) +
                                     "] lies outside the map's range of +-" + Describe(limit) +
                                     " m");
    }
    cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                    static_cast<float>(p.z()));
  }
  const octomap::point3d origin(static_cast<float>(sensor_origin.x()),
                                static_cast<float>(sensor_origin.y()),
                                static_cast<float>(sensor_origin.z()));
  const double octomap_range = max_range > 0 ? max_range : -1.0;
  // Each ray's end as OctoMap's computeUpdate finds it, in its float arithmetic: the point, or
  // for a point beyond max range the point at max range along its ray, which only clears.
  std::vector<octomap::point3d> ends(cloud.size());
  std::vector<bool> hits(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const octomap::point3d& p = cloud[i];
    hits[i] = octomap_range < 0.0 || (p - origin).norm() <= octomap_range;
    if (hits[i]) {
      ends[i] = p;
    } else {
      ++stats.points_beyond_range;
      const octomap::point3d direction = (p - origin).normalized();
      ends[i] = origin + direction * float(octomap_range);
    }
  }
  stats.dense = options.dense && IntegrateDense(tree_.get(), ends, hits, origin, options);
  if (!stats.dense) {
    tree_->insertPointCloud(cloud, origin, octomap_range, /*lazy_eval=*/false,
                            /*discretize=*/false);
  }
  ++scans_;
  return stats;
}

Box PartialModel::WorkspaceBounds() const {
  const Vec3 half = Vec3::Constant(0.5 * config_.resolution);
  return Box{CenterOf(workspace_keys_.min) - half, CenterOf(workspace_keys_.max) + half};
}

bool PartialModel::HasMeasurements() const { return tree_->getRoot() != nullptr; }

Status PartialModel::SetProbability(const VoxelKey& key, double probability) {
  if (!(probability > 0.0 && probability < 1.0)) {
    return Status::InvalidArgument("probability must be in (0, 1), got " + Describe(probability));
  }
  const double clamped = std::clamp(probability, config_.clamp_min, config_.clamp_max);
  tree_->setNodeValue(ToOctomap(key), float(octomap::logodds(clamped)), /*lazy_eval=*/false);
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
  for (std::uint32_t index : grid.WorkspaceIndices()) {
    if (keep(index)) keys.push_back(grid.KeyAt(index));
  }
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
  octomap::KeyRay ray;
  const octomap::point3d a(static_cast<float>(from.x()), static_cast<float>(from.y()),
                           static_cast<float>(from.z()));
  const octomap::point3d b(static_cast<float>(to.x()), static_cast<float>(to.y()),
                           static_cast<float>(to.z()));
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

ModelStats PartialModel::Stats() const {
  ModelStats stats;
  const WorkspaceGrid grid(*this);
  for (std::uint32_t index : grid.WorkspaceIndices()) {
    ++stats.workspace_voxels;
    switch (grid.Class(index)) {
      case VoxelClass::kOccupied:
        ++stats.occupied;
        break;
      case VoxelClass::kFree:
        ++stats.free;
        break;
      case VoxelClass::kUnknown:
        ++stats.unknown;
        if (grid.IsVisibleUnknown(index)) ++stats.visible_unknown;
        if (grid.IsFrontierUnknown(index)) ++stats.frontier_unknown;
        break;
    }
  }
  stats.tree_nodes = tree_->size();
  stats.tree_leaves = tree_->getNumLeafNodes();
  stats.memory_bytes = tree_->memoryUsage();
  stats.scans = scans_;
  return stats;
}

Status PartialModel::Save(std::ostream& out, ModelFormat format) const {
  const bool written =
      format == ModelFormat::kBinary ? tree_->writeBinaryConst(out) : tree_->write(out);
  if (!written || !out) return Status::Internal("writing the model failed");
  return Status::Ok();
}

}  // namespace vantage
