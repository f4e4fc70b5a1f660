#include "vantage/visibility.h"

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

ReferenceEngine::ReferenceEngine(const WorkspaceGrid& grid, const Sensor& sensor)
    : grid_(grid), sensor_(sensor), workspace_bounds_(grid.model().WorkspaceBounds()) {}

void ReferenceEngine::Trace(const Pose& sensor_pose, ViewTrace* trace,
                            const StopCheck* stop) const {
  trace->Clear();
  const PartialModel& model = grid_.model();
  const Vec3 origin = sensor_pose.translation();
  std::vector<VoxelKey> keys;
  trace->rays.reserve(sensor_.rays().size());
  for (const Vec3& sensor_ray : sensor_.rays()) {
    if (stop != nullptr && trace->rays.size() % 1024 == 1023 && !PollStop(*stop).ok()) {
      trace->stopped = true;
      return;
    }
    // A vector grows by doubling: half the allowance in use may become all of it.
    if (trace->PassesAllowance(2 * trace->voxels.size())) return;
    const Vec3 direction = sensor_pose.linear() * sensor_ray;
    TracedRay ray;
    ray.begin = static_cast<std::uint32_t>(trace->voxels.size());
    Vec3 from, to;
    if (RaySegment(origin, direction, workspace_bounds_, sensor_.config().min_depth,
                   sensor_.config().max_depth, model.resolution(), &from, &to) &&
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

FastEngine::FastEngine(const WorkspaceGrid& grid, const Sensor& sensor, RayWalk walk) {
  const internal::RayWalker& walker = internal::WalkerFor(walk);
  walk_ = walker.kind();
  walker_ = walker.ForView(internal::ViewWalkSetUp(grid, sensor));
}

FastEngine::~FastEngine() = default;

void FastEngine::Trace(const Pose& sensor_pose, ViewTrace* trace, const StopCheck* stop) const {
  walker_->Trace(sensor_pose, trace, stop);
}

StatusOr<std::unique_ptr<VisibilityEngine>> MakeEngine(EngineKind kind, const WorkspaceGrid& grid,
                                                       const Sensor& sensor) {
  if (kind == EngineKind::kFast) {
    return std::unique_ptr<VisibilityEngine>(std::make_unique<FastEngine>(grid, sensor));
  }
  return std::unique_ptr<VisibilityEngine>(std::make_unique<ReferenceEngine>(grid, sensor));
}

}  // namespace vantage
