// Scan integration: checking a scan, bounding what it may grow, and integrating it by the dense
// path (a byte map over the scan's keys) or OctoMap's own.
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "block_update.h"
#include "buffer_pool.h"
#include "cell_update.h"
#include "miss_cover.h"
#include "model_internal.h"
#include "octomap_keys.h"
#include "simd/ray_walker.h"
#include "vantage/partial_model.h"
#include "vantage/thread_pool.h"
#include "vantage/workspace_grid.h"

namespace vantage {

using internal::CellUpdate;
using internal::Describe;
using internal::FromOctomap;
using internal::ToOctomap;

namespace {

// The dense integration's byte maps (buffer_pool.h).
internal::BufferPool<std::vector<std::uint8_t>>& MarkBuffers() {
  static internal::BufferPool<std::vector<std::uint8_t>> pool(
      64u << 20, &internal::VectorBytes<std::vector<std::uint8_t>>);
  return pool;
}

// A scan's end points and ends of its rays without a return, in OctoMap's floats.
internal::BufferPool<octomap::Pointcloud>& CloudBuffers() {
  static internal::BufferPool<octomap::Pointcloud> pool(
      64u << 20, [](const octomap::Pointcloud& cloud) { return cloud.size() * sizeof(float) * 3; });
  return pool;
}
internal::BufferPool<std::vector<octomap::point3d>>& EndBuffers() {
  static internal::BufferPool<std::vector<octomap::point3d>> pool(
      64u << 20, &internal::VectorBytes<std::vector<octomap::point3d>>);
  return pool;
}

// Passes over a scan's rays go in chunks of this many, on the pool's threads when there is one.
constexpr std::size_t kRayChunk = 16384;
std::size_t RayChunks(std::size_t rays) { return (rays + kRayChunk - 1) / kRayChunk; }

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

// The key boxes of a dense integration: the byte map's, which holds every key a ray records (with
// slack for the DDA's rounding), and within it the box whose cells are updated.
struct DenseBox {
  int lo[3] = {}, hi[3] = {}, update_lo[3] = {}, update_hi[3] = {};
  std::int64_t dims[3] = {};  // of the map's box
  std::uint64_t cells = 1;    // of the map's box
  Box reach;                  // clipped: a ray that does not come into it is not walked

  bool InUpdateBox(const int key[3]) const {
    for (int axis = 0; axis < 3; ++axis) {
      if (key[axis] < update_lo[axis] || key[axis] > update_hi[axis]) return false;
    }
    return true;
  }
};

// The dense integration's first step: its boxes. Clipped, the update box is `clip_to`; otherwise
// it holds every ray's keys.
DenseBox DenseBoxOf(const octomap::OcTree& tree, const ScanRays& scan,
                    const std::optional<KeyBox>& clip_to) {
  const double resolution = tree.getResolution();
  DenseBox box;
  if (clip_to) {
    for (int axis = 0; axis < 3; ++axis) {
      box.update_lo[axis] = clip_to->min[axis];
      box.update_hi[axis] = clip_to->max[axis];
      box.lo[axis] = box.update_lo[axis] - 2;
      box.hi[axis] = box.update_hi[axis] + 2;
    }
  } else {
    // A ray's keys lie between its end keys.
    for (int axis = 0; axis < 3; ++axis) {
      box.lo[axis] = box.hi[axis] = tree.coordToKey(scan.origin(axis));
    }
    for (std::size_t i = 0; i < scan.size(); ++i) {
      bool hit = false;
      const octomap::point3d end = scan.End(i, &hit);
      for (int axis = 0; axis < 3; ++axis) {
        const int key = tree.coordToKey(end(axis));
        box.lo[axis] = std::min(box.lo[axis], key);
        box.hi[axis] = std::max(box.hi[axis], key);
      }
    }
    for (int axis = 0; axis < 3; ++axis) {
      box.update_lo[axis] = box.lo[axis] -= 1;
      box.update_hi[axis] = box.hi[axis] += 1;
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    box.dims[axis] = box.hi[axis] - box.lo[axis] + 1;
    box.cells *= std::uint64_t(box.dims[axis]);
  }
  if (clip_to) {
    for (int axis = 0; axis < 3; ++axis) {
      box.reach.min[axis] = tree.keyToCoord(clip_to->min[axis]) - 1.5 * resolution;
      box.reach.max[axis] = tree.keyToCoord(clip_to->max[axis]) + 1.5 * resolution;
    }
  }
  return box;
}

// The misses the walk must walk (indices into scan.miss_ends), after covering the others into
// `map` where that applies and pays; every miss when not.
std::optional<std::vector<std::uint32_t>> CoverMisses(const ScanRays& scan, double resolution,
                                                      const IntegrationOptions& options,
                                                      const DenseBox& box, const CellUpdate& update,
                                                      const internal::KeyMap& map) {
  if (options.miss_marking == MissMarking::kWalk || scan.miss_ends.empty()) return std::nullopt;
  internal::MissCover cover(scan.origin, scan.miss_ends, scan.octomap_range, resolution,
                            box.update_lo, box.update_hi, options.pool);
  const internal::SettledVoxels settled = update.settled();
  if (!cover.Prepare(settled, /*always=*/options.miss_marking == MissMarking::kCover)) {
    return std::nullopt;
  }
  return cover.Mark(map, settled);
}

// The second step: the scan's keys marked in `marks`, a byte map over the box: 1 = traversed
// (free), 2 = end point (occupied). A map per thread slot while they fit in kPrivateMapBytes (no
// atomics, no cache lines passed between cores), merged after the walk; one shared map otherwise.
// Clipped, the misses may be covered instead of walked (`covered`). Returns the (first, merged)
// map.
internal::KeyMap MarkScan(const octomap::OcTree& tree, const CellUpdate& update,
                          const ScanRays& scan, const IntegrationOptions& options,
                          const std::optional<KeyBox>& clip_to, const DenseBox& box,
                          std::vector<std::uint8_t>& marks, bool* covered) {
  const double resolution = tree.getResolution();
  const std::uint64_t cells = box.cells;
  constexpr std::uint64_t kPrivateMapBytes = 48ull << 20;
  const std::size_t slots = options.pool ? options.pool->slots() : 1;
  const bool private_maps = slots > 1 && cells * slots <= kPrivateMapBytes;
  const std::size_t maps = private_maps ? slots : 1;
  marks.assign(cells * maps, 0);
  const internal::KeyMap shared_map{marks.data(),
                                    !private_maps && slots > 1,
                                    {box.lo[0], box.lo[1], box.lo[2]},
                                    {box.dims[0], box.dims[1], box.dims[2]},
                                    {1, box.dims[0], box.dims[0] * box.dims[1]}};
  // The rays to walk: every point's, and the misses not covered.
  const std::optional<std::vector<std::uint32_t>> misses_to_walk =
      clip_to ? CoverMisses(scan, resolution, options, box, update, shared_map) : std::nullopt;
  *covered = misses_to_walk.has_value();
  const std::size_t points = scan.cloud.size();
  const std::size_t to_walk = misses_to_walk ? points + misses_to_walk->size() : scan.size();
  const auto ray_number = [&](std::size_t i) {
    return misses_to_walk && i >= points ? points + (*misses_to_walk)[i - points] : i;
  };
  const internal::RayWalker& walker = internal::WalkerFor(options.walk);
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  constexpr std::size_t kChunk = 1024;
  const Vec3 from = FromOctomap(scan.origin);
  const auto run_chunk = [&](std::size_t chunk, std::size_t slot) {
    internal::KeyMap map = shared_map;
    if (private_maps) map.cells += slot * cells;
    internal::MarkedRay rays[kChunk];
    std::size_t count = 0;
    const std::size_t end_of_chunk = std::min(to_walk, (chunk + 1) * kChunk);
    for (std::size_t j = chunk * kChunk; j < end_of_chunk; ++j) {
      bool hit = false;
      const octomap::point3d end = scan.End(ray_number(j), &hit);
      if (hit) {
        octomap::OcTreeKey key;
        if (tree.coordToKeyChecked(end, key)) {
          const int end_key[3] = {key[0], key[1], key[2]};
          if (box.InUpdateBox(end_key)) internal::MarkCell(map, map.Cell(end_key), 2);
        }
      }
      if (!clip_to) {
        rays[count++] = {end, -kInfinity, kInfinity, 0.0};
        continue;
      }
      Vec3 direction = FromOctomap(end) - from;
      const double length = direction.norm();
      if (!(length > 0)) continue;
      direction /= length;
      double t_near = 0, t_far = length;
      if (!box.reach.ClipRay(from, direction, &t_near, &t_far)) continue;
      rays[count++] = {end, t_near - resolution, t_far + resolution, t_near - 2 * resolution};
    }
    walker.MarkRayKeys(scan.origin, rays, count, resolution, map);
  };
  const std::size_t chunks = (to_walk + kChunk - 1) / kChunk;
  ParallelForOn(options.pool, chunks, run_chunk);
  // The slots' maps into the first.
  for (std::size_t map = 1; map < maps; ++map) {
    const std::uint8_t* other = marks.data() + map * cells;
    std::uint8_t* first = marks.data();
    for (std::uint64_t cell = 0; cell < cells; ++cell) first[cell] |= other[cell];
  }
  return shared_map;
}

// The dense path of Integrate; false when the scan's byte map would be too large. With `clip_to`,
// only the voxels of that key box are updated: each ray is walked exactly as computeRayKeys walks
// it from the origin, but is advanced (exactly, AdvanceTo) to two voxels before it comes near the
// box, records keys from a voxel before and stops a voxel after; an end point outside the box
// updates nothing, and a ray that does not come within a voxel and a half is not walked.
bool IntegrateDense(octomap::OcTree* tree, const CellUpdate& update, const ScanRays& scan,
                    const IntegrationOptions& options, const std::optional<KeyBox>& clip_to,
                    bool* covered) {
  const DenseBox box = DenseBoxOf(*tree, scan, clip_to);
  // Clipped, the map is the workspace's and its ring's (a byte a voxel, a sixth of the snapshot a
  // session keeps): never too large for the plain path to be better.
  if (!clip_to && box.cells > options.max_dense_voxels) return false;
  const internal::BufferPool<std::vector<std::uint8_t>>::Lease buffer(MarkBuffers());
  const internal::KeyMap map =
      MarkScan(*tree, update, scan, options, clip_to, box, *buffer, covered);
  // The third step: each marked voxel's one update, occupied winning, a block at a time.
  internal::ApplyMarksByBlock(tree, update, map, box.update_lo, box.update_hi);
  return true;
}

// OctoMap's own path with rays without a return: its computeUpdate for the points, the misses'
// keys added to the free set, each key updated once (occupied winning), as insertPointCloud does.
void IntegratePlain(octomap::OcTree* tree, const CellUpdate& update,
                    const octomap::Pointcloud& cloud,
                    const std::vector<octomap::point3d>& miss_ends, const octomap::point3d& origin,
                    double octomap_range) {
  if (miss_ends.empty() && !update.keeps_surfaces() && !update.keeps_cells()) {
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
  for (const octomap::OcTreeKey& key : free_cells) update(key, false);
  for (const octomap::OcTreeKey& key : occupied_cells) update(key, true);
  tree->updateInnerOccupancy();
}

}  // namespace

StatusOr<IntegrationStats> PartialModel::Integrate(const std::vector<Vec3>& points_world,
                                                   const Vec3& sensor_origin, double max_range,
                                                   const IntegrationOptions& options) {
  return Integrate(points_world, {}, sensor_origin, max_range, options);
}

namespace {

// Whether every point lies within +-limit on each axis (so is finite): one pass without branches,
// for the scans that are fine.
bool AllWithinRange(const std::vector<Vec3>& points, double limit) {
  bool within = true;
  for (const Vec3& p : points) {
    // As ints: clang's -Wbitwise-instead-of-logical asks a branch-free and to be spelled so.
    within &=
        int(std::abs(p.x()) < limit) & int(std::abs(p.y()) < limit) & int(std::abs(p.z()) < limit);
  }
  return within;
}

// Whether every direction is finite with a norm within 1e-3 of 1, as ValidateScan asks. The square
// of the norm decides where it is clearly inside (no root taken); at the band's edges, or for NaN
// and infinities, the norm itself.
bool AllUnitVectors(const std::vector<Vec3>& directions) {
  constexpr double kLowest = 0.999 * 0.999 * (1 + 1e-12), kHighest = 1.001 * 1.001 * (1 - 1e-12);
  bool unit = true;
  for (const Vec3& d : directions) {
    const double squared = d.squaredNorm();
    if (squared >= kLowest && squared <= kHighest) continue;
    unit &= std::abs(d.norm() - 1.0) <= 1e-3;
  }
  return unit;
}

}  // namespace

Status PartialModel::ValidateScan(const std::vector<Vec3>& points_world,
                                  const std::vector<Vec3>& miss_directions,
                                  const Vec3& sensor_origin, double max_range) const {
  VANTAGE_RETURN_IF_ERROR(ValidateFinite(sensor_origin, "sensor_origin"));
  if (std::isnan(max_range)) return Status::InvalidArgument("max_range must not be NaN");
  if (!miss_directions.empty() && !(max_range > 0 && std::isfinite(max_range))) {
    return Status::InvalidArgument(
        "miss_directions clear free space up to max_range, which must then be > 0 and finite");
  }
  // Stay clear of the addressable range's edge so every ray's keys exist (model_internal.h).
  const double limit = internal::AddressableHalfRange(config_.resolution);
  if ((sensor_origin.array().abs() >= limit).any()) {
    return Status::InvalidArgument("sensor_origin lies outside the map's range of +-" +
                                   Describe(limit) + " m");
  }
  if (!miss_directions.empty() && ((sensor_origin.array().abs() + max_range) >= limit).any()) {
    return Status::InvalidArgument("max_range reaches beyond the map's range of +-" +
                                   Describe(limit) + " m");
  }
  if (AllWithinRange(points_world, limit) && AllUnitVectors(miss_directions)) return Status::Ok();
  // Something is wrong: the first bad point or direction, named.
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

namespace {

// The points inside `workspace` and the rays (origin to end, as integrated) that cross it, in
// chunks on the pool's threads (a 640x480 scan has 307 200 rays).
void CountWorkspaceReach(const ScanRays& rays, const Box& workspace, ThreadPool* pool,
                         IntegrationStats* stats) {
  const Vec3 origin(rays.origin.x(), rays.origin.y(), rays.origin.z());
  struct alignas(64) Counts {  // a cache line each: the threads write them
    std::size_t points = 0, crossing = 0;
  };
  std::vector<Counts> counts(RayChunks(rays.size()));
  const auto run_chunk = [&](std::size_t chunk, std::size_t) {
    const std::size_t first = chunk * kRayChunk, last = std::min(rays.size(), first + kRayChunk);
    Counts mine;
    for (std::size_t i = first; i < std::min(last, rays.cloud.size()); ++i) {
      bool hit = false;
      const octomap::point3d end = rays.End(i, &hit);
      const Vec3 to(end.x(), end.y(), end.z());
      if (hit && workspace.Contains(to)) ++mine.points;
      mine.crossing += workspace.MeetsSegment(origin, to) ? 1 : 0;
    }
    for (std::size_t i = std::max(first, rays.cloud.size()); i < last; ++i) {
      const octomap::point3d& end = rays.miss_ends[i - rays.cloud.size()];
      mine.crossing += workspace.MeetsSegment(origin, Vec3(end.x(), end.y(), end.z())) ? 1 : 0;
    }
    counts[chunk] = mine;
  };
  ParallelForOn(pool, counts.size(), run_chunk);
  for (const Counts& chunk : counts) {
    stats->points_in_workspace += chunk.points;
    stats->rays_in_workspace += chunk.crossing;
  }
}

}  // namespace

std::string PartialModel::NoWorkspaceVoxelSentence() const {
  const Box box = WorkspaceBounds();
  const auto point = [](const Vec3& p) {
    char text[96];
    std::snprintf(text, sizeof(text), "(%.3g, %.3g, %.3g)", p.x(), p.y(), p.z());
    return std::string(text);
  };
  return "reached the workspace box " + point(box.min) + " to " + point(box.max) +
         " m: check the sensor pose, the points' frame and units, and the session's workspace";
}

StatusOr<IntegrationStats> PartialModel::Integrate(const std::vector<Vec3>& points_world,
                                                   const std::vector<Vec3>& miss_directions,
                                                   const Vec3& sensor_origin, double max_range,
                                                   const IntegrationOptions& options) {
  VANTAGE_RETURN_IF_ERROR(ValidateScan(points_world, miss_directions, sensor_origin, max_range));
  IntegrationStats stats;
  stats.points = points_world.size();
  stats.misses = miss_directions.size();
  const internal::BufferPool<octomap::Pointcloud>::Lease cloud_buffer(CloudBuffers());
  octomap::Pointcloud& cloud = *cloud_buffer;
  cloud.clear();
  cloud.reserve(points_world.size());
  for (const Vec3& p : points_world) cloud.push_back(ToOctomap(p));
  const octomap::point3d origin = ToOctomap(sensor_origin);
  const double octomap_range = max_range > 0 ? max_range : -1.0;
  // A ray without a return ends at max range along its direction, in OctoMap's float arithmetic.
  const internal::BufferPool<std::vector<octomap::point3d>>::Lease ends_buffer(EndBuffers());
  std::vector<octomap::point3d>& miss_ends = *ends_buffer;
  miss_ends.resize(miss_directions.size());
  const auto end_chunk = [&](std::size_t chunk, std::size_t) {
    const std::size_t first = chunk * kRayChunk;
    const std::size_t last = std::min(miss_directions.size(), first + kRayChunk);
    for (std::size_t i = first; i < last; ++i) {
      miss_ends[i] = origin + ToOctomap(miss_directions[i]) * float(octomap_range);
    }
  };
  ParallelForOn(options.pool, RayChunks(miss_directions.size()), end_chunk);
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
  CountWorkspaceReach(rays, WorkspaceBounds(), options.pool, &stats);
  if (stats.rays_in_workspace == 0) {
    stats.warnings.push_back({ScanWarningCode::kNoWorkspaceVoxel,
                              "no point or ray of the scan " + NoWorkspaceVoxelSentence()});
  } else {
    workspace_reached_ = true;
  }
  const CellUpdate update(tree_.get(), config_, WritableSnapshot());
  stats.dense =
      options.dense && IntegrateDense(tree_.get(), update, rays, options, clip_to, &stats.covered);
  stats.clipped = stats.dense && clip_to.has_value();
  if (!stats.dense) IntegratePlain(tree_.get(), update, cloud, miss_ends, origin, octomap_range);
  ++scans_;
  return stats;
}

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

}  // namespace vantage
