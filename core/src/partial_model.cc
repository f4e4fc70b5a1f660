#include "vantage/partial_model.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <istream>
#include <iterator>
#include <limits>
#include <mutex>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <streambuf>
#include <string_view>

#include "neighbourhood.h"
#include "octomap_file.h"
#include "simd/ray_walker.h"
#include "vantage/thread_pool.h"
#include "vantage/workspace_grid.h"

namespace vantage {
namespace {

// The dense integration's byte maps, kept from scan to scan (of any model) so that a scan touches
// no fresh pages: as many as scans run at once, each kept while it is at most 64 MB.
class MarkBuffers {
 public:
  static std::unique_ptr<std::vector<std::uint8_t>> Take() {
    std::lock_guard<std::mutex> lock(Mutex());
    if (Free().empty()) return std::make_unique<std::vector<std::uint8_t>>();
    std::unique_ptr<std::vector<std::uint8_t>> buffer = std::move(Free().back());
    Free().pop_back();
    return buffer;
  }
  static void GiveBack(std::unique_ptr<std::vector<std::uint8_t>> buffer) {
    if (buffer->capacity() > (64u << 20)) return;
    std::lock_guard<std::mutex> lock(Mutex());
    Free().push_back(std::move(buffer));
  }

 private:
  static std::mutex& Mutex() {
    static std::mutex mutex;
    return mutex;
  }
  static std::vector<std::unique_ptr<std::vector<std::uint8_t>>>& Free() {
    static std::vector<std::unique_ptr<std::vector<std::uint8_t>>> free;
    return free;
  }
};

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
      CheckRange("model.unknown_min", config.band.unknown_min, 0.0, 0.5, false));
  VANTAGE_RETURN_IF_ERROR(
      CheckRange("model.unknown_max", config.band.unknown_max, 0.5, 1.0, false));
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
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Status::InvalidArgument("model data could not be read");
  return Load(std::string_view(file), format, std::move(config));
}

namespace {

// A read-only stream over bytes held elsewhere, so that OctoMap reads them without a copy.
class ViewBuffer : public std::streambuf {
 public:
  explicit ViewBuffer(std::string_view bytes) {
    char* begin = const_cast<char*>(bytes.data());  // only ever read
    setg(begin, begin, begin + bytes.size());
  }
};

}  // namespace

StatusOr<PartialModel> PartialModel::Load(std::string_view file, ModelFormat format,
                                          PartialModelConfig config) {
  // OctoMap reads only what has been checked whole (octomap_file.h says why).
  StatusOr<OctomapFileHeader> header = ReadOctomapFileHeader(file, format);
  if (!header.ok()) return header.status();
  const std::string_view data = file.substr(header->data_offset);
  VANTAGE_RETURN_IF_ERROR(CheckOctomapNodes(data, format, header->size));
  auto tree = std::make_unique<octomap::OcTree>(header->resolution);
  if (header->size > 0) {
    ViewBuffer buffer(data);
    std::istream nodes(&buffer);
    if (format == ModelFormat::kBinary) {
      tree->readBinaryData(nodes);
    } else {
      tree->readData(nodes);
    }
    if (!nodes || tree->size() != header->size) {
      return Status::Internal("OctoMap read a checked model file differently");
    }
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

// A scan's rays, as OctoMap's computeUpdate ends them in its float arithmetic: the point, or for a
// point beyond max range the point at max range along its ray, which only clears; a ray without a
// return ends at max range along its direction and only clears.
struct ScanRays {
  const octomap::Pointcloud& cloud;
  const std::vector<octomap::point3d>& miss_ends;
  octomap::point3d origin;
  double octomap_range;  // < 0: unlimited

  std::size_t size() const { return cloud.size() + miss_ends.size(); }
  // The end of ray i, and whether it marks its voxel occupied.
  octomap::point3d End(std::size_t i, bool* hit) const {
    if (i >= cloud.size()) {
      *hit = false;
      return miss_ends[i - cloud.size()];
    }
    const octomap::point3d& p = cloud[i];
    *hit = octomap_range < 0.0 || (p - origin).norm() <= octomap_range;
    if (*hit) return p;
    return origin + (p - origin).normalized() * float(octomap_range);
  }
};

// The dense path of Integrate; false when the scan's byte map would be too large. With `clip_to`,
// only the voxels of that key box are updated: each ray is walked exactly as computeRayKeys walks
// it from the origin, but is advanced (exactly, AdvanceTo) to two voxels before it comes near the
// box, records keys from a voxel before and stops a voxel after; an end point outside the box
// updates nothing, and a ray that does not come within a voxel and a half is not walked.
bool IntegrateDense(octomap::OcTree* tree, const ScanRays& scan, const IntegrationOptions& options,
                    const std::optional<KeyBox>& clip_to) {
  const double resolution = tree->getResolution();
  // The box the byte map covers: every key a ray records, with slack for the DDA's rounding; and
  // the box whose cells are updated.
  int lo[3], hi[3], update_lo[3], update_hi[3];
  if (clip_to) {
    for (int axis = 0; axis < 3; ++axis) {
      update_lo[axis] = clip_to->min[axis];
      update_hi[axis] = clip_to->max[axis];
      lo[axis] = update_lo[axis] - 2;
      hi[axis] = update_hi[axis] + 2;
    }
  } else {
    // A ray's keys lie between its end keys.
    for (int axis = 0; axis < 3; ++axis) lo[axis] = hi[axis] = tree->coordToKey(scan.origin(axis));
    for (std::size_t i = 0; i < scan.size(); ++i) {
      bool hit = false;
      const octomap::point3d end = scan.End(i, &hit);
      for (int axis = 0; axis < 3; ++axis) {
        const int key = tree->coordToKey(end(axis));
        lo[axis] = std::min(lo[axis], key);
        hi[axis] = std::max(hi[axis], key);
      }
    }
    for (int axis = 0; axis < 3; ++axis) {
      update_lo[axis] = lo[axis] -= 1;
      update_hi[axis] = hi[axis] += 1;
    }
  }
  std::int64_t dims[3];
  std::uint64_t cells = 1;
  for (int axis = 0; axis < 3; ++axis) {
    dims[axis] = hi[axis] - lo[axis] + 1;
    cells *= std::uint64_t(dims[axis]);
  }
  if (cells > options.max_dense_voxels) return false;
  // A byte map per thread slot while they fit in kPrivateMapBytes (no atomics, no cache lines
  // passed between cores), merged after the walk; one shared map otherwise. 1 = traversed (free),
  // 2 = end point (occupied).
  constexpr std::uint64_t kPrivateMapBytes = 48ull << 20;
  const std::size_t slots = options.pool ? options.pool->slots() : 1;
  const bool private_maps = slots > 1 && cells * slots <= kPrivateMapBytes;
  const std::size_t maps = private_maps ? slots : 1;
  std::unique_ptr<std::vector<std::uint8_t>> buffer = MarkBuffers::Take();
  std::vector<std::uint8_t>& marks = *buffer;
  marks.assign(cells * maps, 0);
  const internal::KeyMap shared_map{marks.data(),
                                    !private_maps && slots > 1,
                                    {lo[0], lo[1], lo[2]},
                                    {dims[0], dims[1], dims[2]},
                                    {1, dims[0], dims[0] * dims[1]}};
  Box reach;
  if (clip_to) {
    for (int axis = 0; axis < 3; ++axis) {
      reach.min[axis] = tree->keyToCoord(clip_to->min[axis]) - 1.5 * resolution;
      reach.max[axis] = tree->keyToCoord(clip_to->max[axis]) + 1.5 * resolution;
    }
  }
  const auto in_update_box = [&](const int key[3]) {
    for (int axis = 0; axis < 3; ++axis) {
      if (key[axis] < update_lo[axis] || key[axis] > update_hi[axis]) return false;
    }
    return true;
  };
  const internal::RayWalker& walker = internal::WalkerFor(options.walk);
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  constexpr std::size_t kChunk = 1024;
  const Vec3 from(scan.origin.x(), scan.origin.y(), scan.origin.z());
  const auto run_chunk = [&](std::size_t chunk, std::size_t slot) {
    internal::KeyMap map = shared_map;
    if (private_maps) map.cells += slot * cells;
    internal::MarkedRay rays[kChunk];
    std::size_t count = 0;
    const std::size_t end_of_chunk = std::min(scan.size(), (chunk + 1) * kChunk);
    for (std::size_t i = chunk * kChunk; i < end_of_chunk; ++i) {
      bool hit = false;
      const octomap::point3d end = scan.End(i, &hit);
      if (hit) {
        octomap::OcTreeKey key;
        if (tree->coordToKeyChecked(end, key)) {
          const int end_key[3] = {key[0], key[1], key[2]};
          if (in_update_box(end_key)) internal::MarkCell(map, map.Cell(end_key), 2);
        }
      }
      if (!clip_to) {
        rays[count++] = {end, -kInfinity, kInfinity, 0.0};
        continue;
      }
      Vec3 direction = Vec3(end.x(), end.y(), end.z()) - from;
      const double length = direction.norm();
      if (!(length > 0)) continue;
      direction /= length;
      double t_near = 0, t_far = length;
      if (!reach.ClipRay(from, direction, &t_near, &t_far)) continue;
      rays[count++] = {end, t_near - resolution, t_far + resolution, t_near - 2 * resolution};
    }
    walker.MarkRayKeys(scan.origin, rays, count, resolution, map);
  };
  const std::size_t chunks = (scan.size() + kChunk - 1) / kChunk;
  if (options.pool != nullptr) {
    options.pool->ParallelFor(chunks, run_chunk);
  } else {
    for (std::size_t chunk = 0; chunk < chunks; ++chunk) run_chunk(chunk, 0);
  }
  // The slots' maps into the first.
  for (std::size_t map = 1; map < maps; ++map) {
    const std::uint8_t* other = marks.data() + map * cells;
    std::uint8_t* first = marks.data();
    for (std::uint64_t cell = 0; cell < cells; ++cell) first[cell] |= other[cell];
  }
  // One update per voxel of the update box, occupied winning over free; inner nodes once at the
  // end.
  octomap::OcTreeKey key;
  for (int z = update_lo[2]; z <= update_hi[2]; ++z) {
    key[2] = octomap::key_type(z);
    for (int y = update_lo[1]; y <= update_hi[1]; ++y) {
      key[1] = octomap::key_type(y);
      const int row_key[3] = {update_lo[0], y, z};
      std::size_t cell = shared_map.Cell(row_key);
      for (int x = update_lo[0]; x <= update_hi[0]; ++x, ++cell) {
        if (marks[cell] == 0) continue;
        key[0] = octomap::key_type(x);
        tree->updateNode(key, (marks[cell] & 2) != 0, /*lazy_eval=*/true);
      }
    }
  }
  MarkBuffers::GiveBack(std::move(buffer));
  tree->updateInnerOccupancy();
  tree->prune();
  return true;
}

// OctoMap's own path with rays without a return: its computeUpdate for the points, the misses'
// keys added to the free set, each key updated once (occupied winning), as insertPointCloud does.
void IntegratePlain(octomap::OcTree* tree, const octomap::Pointcloud& cloud,
                    const std::vector<octomap::point3d>& miss_ends, const octomap::point3d& origin,
                    double octomap_range) {
  if (miss_ends.empty()) {
    tree->insertPointCloud(cloud, origin, octomap_range, /*lazy_eval=*/false,
                           /*discretize=*/false);
    return;
  }
  octomap::KeySet free_cells, occupied_cells;
  tree->computeUpdate(cloud, origin, free_cells, occupied_cells, octomap_range);
  octomap::KeyRay ray;
  for (const octomap::point3d& end : miss_ends) {
    if (!tree->computeRayKeys(origin, end, ray)) continue;
    for (const octomap::OcTreeKey& key : ray) {
      if (occupied_cells.count(key) == 0) free_cells.insert(key);
    }
  }
  for (const octomap::OcTreeKey& key : free_cells) tree->updateNode(key, false, true);
  for (const octomap::OcTreeKey& key : occupied_cells) tree->updateNode(key, true, true);
  tree->updateInnerOccupancy();
}

}  // namespace

StatusOr<IntegrationStats> PartialModel::Integrate(const std::vector<Vec3>& points_world,
                                                   const Vec3& sensor_origin, double max_range,
                                                   const IntegrationOptions& options) {
  return Integrate(points_world, {}, sensor_origin, max_range, options);
}

Status PartialModel::ValidateScan(const std::vector<Vec3>& points_world,
                                  const std::vector<Vec3>& miss_directions,
                                  const Vec3& sensor_origin, double max_range) const {
  VANTAGE_RETURN_IF_ERROR(ValidateFinite(sensor_origin, "sensor_origin"));
  if (std::isnan(max_range)) return Status::InvalidArgument("max_range must not be NaN");
  if (!miss_directions.empty() && !(max_range > 0 && std::isfinite(max_range))) {
    return Status::InvalidArgument(
        "miss_directions clear free space up to max_range, which must then be > 0 and finite");
  }
  // Stay clear of the addressable range's edge so every ray's keys exist.
  const double limit = config_.resolution * 32000.0;
  if ((sensor_origin.array().abs() >= limit).any()) {
    return Status::InvalidArgument("sensor_origin lies outside the map's range of +-" +
                                   Describe(limit) + " m");
  }
  if (!miss_directions.empty() && ((sensor_origin.array().abs() + max_range) >= limit).any()) {
    return Status::InvalidArgument("max_range reaches beyond the map's range of +-" +
                                   Describe(limit) + " m");
  }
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
  }
  for (std::size_t i = 0; i < miss_directions.size(); ++i) {
    const Vec3& d = miss_directions[i];
    if (!d.allFinite() || std::abs(d.norm() - 1.0) > 1e-3) {
      return Status::InvalidArgument("miss_directions[" + std::to_string(i) +
                                     "] must be a finite unit vector");
    }
  }
  return Status::Ok();
}

StatusOr<IntegrationStats> PartialModel::Integrate(const std::vector<Vec3>& points_world,
                                                   const std::vector<Vec3>& miss_directions,
                                                   const Vec3& sensor_origin, double max_range,
                                                   const IntegrationOptions& options) {
  VANTAGE_RETURN_IF_ERROR(ValidateScan(points_world, miss_directions, sensor_origin, max_range));
  IntegrationStats stats;
  stats.points = points_world.size();
  stats.misses = miss_directions.size();
  octomap::Pointcloud cloud;
  cloud.reserve(points_world.size());
  for (const Vec3& p : points_world) {
    cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                    static_cast<float>(p.z()));
  }
  const octomap::point3d origin(static_cast<float>(sensor_origin.x()),
                                static_cast<float>(sensor_origin.y()),
                                static_cast<float>(sensor_origin.z()));
  const double octomap_range = max_range > 0 ? max_range : -1.0;
  // A ray without a return ends at max range along its direction, in OctoMap's float arithmetic.
  std::vector<octomap::point3d> miss_ends(miss_directions.size());
  for (std::size_t i = 0; i < miss_directions.size(); ++i) {
    const Vec3& d = miss_directions[i];
    const octomap::point3d direction(float(d.x()), float(d.y()), float(d.z()));
    miss_ends[i] = origin + direction * float(octomap_range);
  }
  if (octomap_range > 0) {
    for (const octomap::point3d& p : cloud) {
      stats.points_beyond_range += (p - origin).norm() <= octomap_range ? 0 : 1;
    }
  }
  const IntegrationRegion region = options.region.value_or(config_.integration_region);
  std::optional<KeyBox> clip_to;
  if (region == IntegrationRegion::kWorkspace) {
    KeyBox ring = workspace_keys_;
    for (int axis = 0; axis < 3; ++axis) {
      ring.min[axis] = std::uint16_t(ring.min[axis] - 1);
      ring.max[axis] = std::uint16_t(ring.max[axis] + 1);
    }
    clip_to = ring;
  }
  const ScanRays rays{cloud, miss_ends, origin, octomap_range};
  stats.dense = options.dense && IntegrateDense(tree_.get(), rays, options, clip_to);
  stats.clipped = stats.dense && clip_to.has_value();
  if (!stats.dense) IntegratePlain(tree_.get(), cloud, miss_ends, origin, octomap_range);
  ++scans_;
  return stats;
}

Box PartialModel::WorkspaceBounds() const {
  const Vec3 half = Vec3::Constant(0.5 * config_.resolution);
  return Box{CenterOf(workspace_keys_.min) - half, CenterOf(workspace_keys_.max) + half};
}

bool PartialModel::HasMeasurements() const { return tree_->getRoot() != nullptr; }

std::size_t PartialModel::MemoryBytes() const { return tree_->memoryUsage(); }

std::uint64_t PartialModel::GrowthBoundBytes(const std::vector<Vec3>& points_world,
                                             const std::vector<Vec3>& miss_directions,
                                             const Vec3& sensor_origin, double max_range,
                                             std::optional<IntegrationRegion> region,
                                             std::size_t current_bytes) const {
  const bool clipped = region.value_or(config_.integration_region) == IntegrationRegion::kWorkspace;
  // In the workspace a ray passes at most the box's diagonal (and its ring).
  const Box bounds = WorkspaceBounds();
  const double diagonal = (bounds.max - bounds.min).norm() + 4.0 * config_.resolution;
  const auto visits = [&](double length) {
    if (clipped) length = std::min(length, diagonal);
    return std::sqrt(3.0) * length / config_.resolution + 3.0;
  };
  double voxels = 0;
  for (const Vec3& point : points_world) {
    const double length = (point - sensor_origin).norm();
    voxels += visits(max_range > 0 ? std::min(length, max_range) : length);
  }
  if (!miss_directions.empty()) voxels += double(miss_directions.size()) * visits(max_range);
  double bytes = voxels * double(kBytesPerNewVoxel);
  if (clipped) {
    // A full box of leaves and their inner nodes (a child array of 8 pointers per 8 leaves and
    // upwards, 16 bytes a node).
    const double edge_x = double(workspace_keys_.max[0] - workspace_keys_.min[0] + 3);
    const double edge_y = double(workspace_keys_.max[1] - workspace_keys_.min[1] + 3);
    const double edge_z = double(workspace_keys_.max[2] - workspace_keys_.min[2] + 3);
    const double full = edge_x * edge_y * edge_z * (16.0 + 80.0 / 7.0) + 16.0 * 80.0;
    bytes = std::min(bytes, std::max(0.0, full - double(current_bytes)));
  }
  return bytes >= 1.8e19 ? std::numeric_limits<std::uint64_t>::max() : std::uint64_t(bytes);
}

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
  // OctoMap's KeyRay allocates and fills room for 100000 keys when made: one per thread, not per
  // ray (computeRayKeys resets it).
  thread_local octomap::KeyRay ray;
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
