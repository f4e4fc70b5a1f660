#include "vantage/visibility.h"

namespace vantage {

const char* EngineKindName(EngineKind kind) {
  return kind == EngineKind::kReference ? "reference" : "fast";
}

StatusOr<EngineKind> EngineKindFromName(const std::string& name) {
  if (name == "reference") return EngineKind::kReference;
  if (name == "fast") return EngineKind::kFast;
  return Status::InvalidArgument("engine must be one of: reference, fast; got '" + name + "'");
}

ReferenceEngine::ReferenceEngine(const WorkspaceGrid& grid, const Sensor& sensor)
    : grid_(grid), sensor_(sensor) {
  const PartialModel& model = grid.model();
  const Vec3 half = Vec3::Constant(0.5 * model.resolution());
  workspace_bounds_.min = model.CenterOf(model.workspace_keys().min) - half;
  workspace_bounds_.max = model.CenterOf(model.workspace_keys().max) + half;
}

void ReferenceEngine::Trace(const Pose& sensor_pose, ViewTrace* trace) const {
  trace->Clear();
  const PartialModel& model = grid_.model();
  const OccupancyBand& band = model.config().band;
  // Keep segment ends off the box faces so float rounding cannot put them outside.
  const double inset = 1e-6 * model.resolution();
  const Vec3 origin = sensor_pose.translation();
  std::vector<VoxelKey> keys;
  trace->rays.reserve(sensor_.rays().size());
  for (const Vec3& sensor_ray : sensor_.rays()) {
    const Vec3 direction = sensor_pose.linear() * sensor_ray;
    TracedRay ray;
    ray.begin = static_cast<std::uint32_t>(trace->voxels.size());
    double t_near = sensor_.config().min_depth;
    double t_far = sensor_.config().max_depth;
    if (workspace_bounds_.ClipRay(origin, direction, &t_near, &t_far) &&
        t_far - t_near > 2 * inset &&
        model.RayKeys(origin + (t_near + inset) * direction, origin + (t_far - inset) * direction,
                      &keys)) {
      for (const VoxelKey& key : keys) {
        if (!model.InWorkspace(key)) continue;
        const double probability = model.Probability(key);
        const VoxelClass voxel_class = band.Classify(probability);
        trace->voxels.push_back({grid_.Index(key), probability, voxel_class});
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

StatusOr<std::unique_ptr<VisibilityEngine>> MakeEngine(EngineKind kind, const WorkspaceGrid& grid,
                                                       const Sensor& sensor) {
  if (kind == EngineKind::kFast) {
    return Status::InvalidArgument("engine 'fast' is not available in this build; use 'reference'");
  }
  return std::unique_ptr<VisibilityEngine>(std::make_unique<ReferenceEngine>(grid, sensor));
}

}  // namespace vantage
