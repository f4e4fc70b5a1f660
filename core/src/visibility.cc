#include "vantage/visibility.h"

#include <octomap/octomap_types.h>

#include <cmath>
#include <limits>

namespace vantage {
namespace {

Box WorkspaceBounds(const PartialModel& model) {
  const Vec3 half = Vec3::Constant(0.5 * model.resolution());
  return Box{model.CenterOf(model.workspace_keys().min) - half,
             model.CenterOf(model.workspace_keys().max) + half};
}

}  // namespace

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
    : grid_(grid), sensor_(sensor), workspace_bounds_(WorkspaceBounds(grid.model())) {}

void ReferenceEngine::Trace(const Pose& sensor_pose, ViewTrace* trace) const {
  trace->Clear();
  const PartialModel& model = grid_.model();
  const Vec3 origin = sensor_pose.translation();
  std::vector<VoxelKey> keys;
  trace->rays.reserve(sensor_.rays().size());
  for (const Vec3& sensor_ray : sensor_.rays()) {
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

FastEngine::FastEngine(const WorkspaceGrid& grid, const Sensor& sensor)
    : grid_(grid),
      sensor_(sensor),
      workspace_bounds_(WorkspaceBounds(grid.model())),
      workspace_min_(grid.model().workspace_keys().min),
      workspace_max_(grid.model().workspace_keys().max),
      grid_origin_(grid.KeyAt(0)),
      resolution_(grid.model().resolution()),
      resolution_factor_(1.0 / grid.model().resolution()) {}

void FastEngine::Trace(const Pose& sensor_pose, ViewTrace* trace) const {
  trace->Clear();
  trace->rays.reserve(sensor_.rays().size());
  const Vec3 origin = sensor_pose.translation();
  constexpr int kMaxVal = 32768;  // OctoMap's tree_max_val for 16 levels
  const std::int64_t strides[3] = {grid_.Stride(0), grid_.Stride(1), grid_.Stride(2)};
  // OctoMap's coordToKey, in its arithmetic.
  const auto to_key = [this](float coordinate) {
    return int(std::floor(resolution_factor_ * double(coordinate))) + kMaxVal;
  };
  const auto key_to_coord = [this](int key) { return (double(key - kMaxVal) + 0.5) * resolution_; };

  for (const Vec3& sensor_ray : sensor_.rays()) {
    const Vec3 direction_d = sensor_pose.linear() * sensor_ray;
    TracedRay ray;
    ray.begin = static_cast<std::uint32_t>(trace->voxels.size());
    Vec3 from_d, to_d;
    if (!RaySegment(origin, direction_d, workspace_bounds_, sensor_.config().min_depth,
                    sensor_.config().max_depth, resolution_, &from_d, &to_d)) {
      ray.end = ray.begin;
      trace->rays.push_back(ray);
      continue;
    }
    // From here on this mirrors PartialModel::RayKeys, that is OctoMap's computeRayKeys plus the
    // end voxel, operation for operation, so that both visit the same voxels.
    const octomap::point3d from(float(from_d.x()), float(from_d.y()), float(from_d.z()));
    const octomap::point3d to(float(to_d.x()), float(to_d.y()), float(to_d.z()));
    int key[3], end_key[3];
    for (int i = 0; i < 3; ++i) {
      key[i] = to_key(from(i));
      end_key[i] = to_key(to(i));
    }
    bool stopped = false;
    // Emits a voxel the way the reference does: workspace voxels only, stop at occupied.
    const auto visit = [&](const int* k) {
      for (int i = 0; i < 3; ++i) {
        if (k[i] < workspace_min_[i] || k[i] > workspace_max_[i]) return;
      }
      const auto index = static_cast<std::uint32_t>((k[0] - grid_origin_[0]) * strides[0] +
                                                    (k[1] - grid_origin_[1]) * strides[1] +
                                                    (k[2] - grid_origin_[2]) * strides[2]);
      const VoxelClass voxel_class = grid_.Class(index);
      trace->voxels.push_back({index, voxel_class});
      if (voxel_class == VoxelClass::kOccupied) {
        ray.hit_occupied = true;
        stopped = true;
      }
    };
    const auto same = [](const int* a, const int* b) {
      return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
    };
    int last[3] = {key[0], key[1], key[2]};
    bool emitted = false;
    if (!same(key, end_key)) {
      visit(key);
      emitted = true;
      octomap::point3d direction = to - from;
      const float length = float(direction.norm());
      direction /= length;
      int step[3];
      double t_max[3], t_delta[3];
      for (int i = 0; i < 3; ++i) {
        step[i] = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
        if (step[i] != 0) {
          double border = key_to_coord(key[i]);
          border += float(step[i] * resolution_ * 0.5);
          t_max[i] = (border - from(i)) / direction(i);
          t_delta[i] = resolution_ / std::fabs(direction(i));
        } else {
          t_max[i] = std::numeric_limits<double>::max();
          t_delta[i] = std::numeric_limits<double>::max();
        }
      }
      while (!stopped) {
        int dim;
        if (t_max[0] < t_max[1]) {
          dim = t_max[0] < t_max[2] ? 0 : 2;
        } else {
          dim = t_max[1] < t_max[2] ? 1 : 2;
        }
        key[dim] += step[dim];
        t_max[dim] += t_delta[dim];
        if (same(key, end_key)) break;
        if (std::min(std::min(t_max[0], t_max[1]), t_max[2]) > length) break;
        visit(key);
        last[0] = key[0], last[1] = key[1], last[2] = key[2];
      }
    }
    // RayKeys appends the end voxel when the traversal did not end on it.
    if (!stopped && (!emitted || !same(last, end_key))) visit(end_key);
    ray.end = static_cast<std::uint32_t>(trace->voxels.size());
    trace->rays.push_back(ray);
  }
}

StatusOr<std::unique_ptr<VisibilityEngine>> MakeEngine(EngineKind kind, const WorkspaceGrid& grid,
                                                       const Sensor& sensor) {
  if (kind == EngineKind::kFast) {
    return std::unique_ptr<VisibilityEngine>(std::make_unique<FastEngine>(grid, sensor));
  }
  return std::unique_ptr<VisibilityEngine>(std::make_unique<ReferenceEngine>(grid, sensor));
}

}  // namespace vantage
