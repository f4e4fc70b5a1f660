#include "vantage/visibility.h"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "simd/ray_walker.h"

namespace vantage {

const char* EngineKindName(EngineKind kind) {
  return kind == EngineKind::kReference ? "reference" : "fast";
}

StatusOr<EngineKind> EngineKindFromName(const std::string& name) {
  if (name == "reference") return EngineKind::kReference;
  if (name == "fast") return EngineKind::kFast;
  return Status::InvalidArgument("engine must be one of: reference, fast; got '" + name + "'");
}

bool RaySegment(const Vec3& origin, const Vec3& direction, const Box& bounds, double min_depth,
                double max_depth, double resolution, Vec3* from, Vec3* to) {
  const double inset = 1e-6 * resolution;
  double t_near = min_depth;
  double t_far = max_depth;
  if (!bounds.ClipRay(origin, direction, &t_near, &t_far) || t_far - t_near <= 2 * inset) {
    return false;
  }
  *from = origin + (t_near + inset) * direction;
  *to = origin + (t_far - inset) * direction;
  return true;
}

namespace {

// A band outside the sensor is the caller's bug.
void CheckBand(const Sensor& sensor, RowBand band) {
  if (band.first_row < 0 || band.rows < 0 || band.first_row + band.rows > sensor.config().height) {
    throw std::out_of_range("row band [" + std::to_string(band.first_row) + ", +" +
                            std::to_string(band.rows) + ") outside the sensor's " +
                            std::to_string(sensor.config().height) + " rows");
  }
}

}  // namespace

int ChunkRows(const Sensor& sensor, int chunk_rays) {
  if (chunk_rays <= 0) return sensor.config().height;
  return std::clamp(chunk_rays / sensor.config().width, 1, sensor.config().height);
}

void VisibilityEngine::Trace(const Pose& sensor_pose, ViewTrace* trace,
                             const StopCheck* stop) const {
  TraceRows(sensor_pose, RowBand{0, sensor_.config().height}, trace, stop);
}

bool VisibilityEngine::TraceInChunks(const Pose& sensor_pose, int rows_per_chunk, ViewTrace* chunk,
                                     const StopCheck* stop,
                                     const std::function<void(ViewTrace&)>& consume) const {
  if (rows_per_chunk < 1) throw std::invalid_argument("TraceInChunks: rows_per_chunk < 1");
  const int height = sensor_.config().height;
  for (int row = 0; row < height; row += rows_per_chunk) {
    if (row > 0 && stop != nullptr && !PollStop(*stop).ok()) {
      chunk->stopped = true;
      return false;
    }
    TraceRows(sensor_pose, RowBand{row, std::min(rows_per_chunk, height - row)}, chunk, stop);
    if (chunk->stopped) return false;
    consume(*chunk);
  }
  return true;
}

ReferenceEngine::ReferenceEngine(const WorkspaceGrid& grid, const Sensor& sensor)
    : VisibilityEngine(sensor), grid_(grid), workspace_bounds_(grid.model().WorkspaceBounds()) {}

void ReferenceEngine::TraceRows(const Pose& sensor_pose, RowBand band, ViewTrace* trace,
                                const StopCheck* stop) const {
  CheckBand(sensor(), band);
  trace->Clear();
  const PartialModel& model = grid_.model();
  const Vec3 origin = sensor_pose.translation();
  std::vector<VoxelKey> keys;
  const std::size_t width = std::size_t(sensor().config().width);
  const auto first = sensor().rays().begin() + std::ptrdiff_t(std::size_t(band.first_row) * width);
  const auto last = first + std::ptrdiff_t(std::size_t(band.rows) * width);
  trace->rays.reserve(std::size_t(last - first));
  for (auto sensor_ray = first; sensor_ray != last; ++sensor_ray) {
    if (stop != nullptr && trace->rays.size() % 1024 == 1023 && !PollStop(*stop).ok()) {
      trace->stopped = true;
      return;
    }
    // A vector grows by doubling: half the allowance in use may become all of it.
    if (trace->PassesAllowance(2 * trace->voxels.size())) return;
    const Vec3 direction = sensor_pose.linear() * *sensor_ray;
    TracedRay ray;
    ray.begin = static_cast<std::uint32_t>(trace->voxels.size());
    Vec3 from, to;
    if (RaySegment(origin, direction, workspace_bounds_, sensor().config().min_depth,
                   sensor().config().max_depth, model.resolution(), &from, &to) &&
        model.RayKeys(from, to, &keys)) {
      for (const VoxelKey& key : keys) {
        if (!model.InWorkspace(key)) continue;
        const VoxelClass voxel_class = model.Classify(key);  // a tree search
        trace->voxels.push_back({grid_.Index(key), voxel_class});
        if (voxel_class == VoxelClass::kOccupied) {
          ray.hit_occupied = true;
          break;
        }
      }
    }
    ray.end = static_cast<std::uint32_t>(trace->voxels.size());
    trace->rays.push_back(ray);
  }
}

FastEngine::FastEngine(const WorkspaceGrid& grid, const Sensor& sensor, RayWalk walk)
    : VisibilityEngine(sensor) {
  const internal::RayWalker& walker = internal::WalkerFor(walk);
  walk_ = walker.kind();
  walker_ = walker.ForView(internal::ViewWalkSetUp(grid, sensor));
}

FastEngine::~FastEngine() = default;

void FastEngine::TraceRows(const Pose& sensor_pose, RowBand band, ViewTrace* trace,
                           const StopCheck* stop) const {
  CheckBand(sensor(), band);
  walker_->Trace(sensor_pose, band, trace, stop);
}

StatusOr<std::unique_ptr<VisibilityEngine>> MakeEngine(EngineKind kind, const WorkspaceGrid& grid,
                                                       const Sensor& sensor) {
  if (kind == EngineKind::kFast) {
    return std::unique_ptr<VisibilityEngine>(std::make_unique<FastEngine>(grid, sensor));
  }
  return std::unique_ptr<VisibilityEngine>(std::make_unique<ReferenceEngine>(grid, sensor));
}

}  // namespace vantage
