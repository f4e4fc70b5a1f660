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
  const std::int64_t stride1 = grid_.Stride(1), stride2 = grid_.Stride(2);
  // Index of key (x, y, z) in the grid: x + y * stride1 + z * stride2 + index_offset.
  const std::int64_t index_offset =
      -(std::int64_t(grid_origin_[0]) + grid_origin_[1] * stride1 + grid_origin_[2] * stride2);
  const int min0 = workspace_min_[0], min1 = workspace_min_[1], min2 = workspace_min_[2];
  const unsigned span0 = unsigned(workspace_max_[0] - min0);
  const unsigned span1 = unsigned(workspace_max_[1] - min1);
  const unsigned span2 = unsigned(workspace_max_[2] - min2);
  const VoxelClass* classes = &grid_.ClassData();
  std::vector<TracedVoxel>& voxels = trace->voxels;
  // OctoMap's coordToKey and keyToCoord, in its arithmetic.
  const auto to_key = [this](float coordinate) {
    return int(std::floor(resolution_factor_ * double(coordinate))) + kMaxVal;
  };
  const auto key_to_coord = [this](int key) { return (double(key - kMaxVal) + 0.5) * resolution_; };

  for (const Vec3& sensor_ray : sensor_.rays()) {
    const Vec3 direction_d = sensor_pose.linear() * sensor_ray;
    TracedRay ray;
    ray.begin = static_cast<std::uint32_t>(voxels.size());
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
    int k0 = to_key(from(0)), k1 = to_key(from(1)), k2 = to_key(from(2));
    const int e0 = to_key(to(0)), e1 = to_key(to(1)), e2 = to_key(to(2));
    bool stopped = false;
    // Records a voxel the way the reference does: workspace voxels only, stop at occupied.
    const auto visit = [&](int x, int y, int z) __attribute__((always_inline)) {
      if (unsigned(x - min0) > span0 || unsigned(y - min1) > span1 || unsigned(z - min2) > span2) {
        return;
      }
      const auto index = static_cast<std::uint32_t>(x + y * stride1 + z * stride2 + index_offset);
      const VoxelClass voxel_class = classes[index];
      voxels.push_back({index, voxel_class});
      stopped = voxel_class == VoxelClass::kOccupied;
    };
    int l0 = k0, l1 = k1, l2 = k2;  // the last key of the list
    const bool single = k0 == e0 && k1 == e1 && k2 == e2;
    if (!single) {
      visit(k0, k1, k2);
      octomap::point3d direction = to - from;
      const float length = float(direction.norm());
      direction /= length;
      int step[3];
      double t_max[3], t_delta[3];
      const int start[3] = {k0, k1, k2};
      for (int i = 0; i < 3; ++i) {
        step[i] = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
        if (step[i] != 0) {
          double border = key_to_coord(start[i]);
          border += float(step[i] * resolution_ * 0.5);
          t_max[i] = (border - from(i)) / direction(i);
          t_delta[i] = resolution_ / std::fabs(direction(i));
        } else {
          t_max[i] = std::numeric_limits<double>::max();
          t_delta[i] = std::numeric_limits<double>::max();
        }
      }
      double m0 = t_max[0], m1 = t_max[1], m2 = t_max[2];
      const double d0 = t_delta[0], d1 = t_delta[1], d2 = t_delta[2];
      const int s0 = step[0], s1 = step[1], s2 = step[2];
      const double limit = length;
      while (!stopped) {
        if (m0 < m1) {
          if (m0 < m2) {
            k0 += s0;
            m0 += d0;
          } else {
            k2 += s2;
            m2 += d2;
          }
        } else if (m1 < m2) {
          k1 += s1;
          m1 += d1;
        } else {
          k2 += s2;
          m2 += d2;
        }
        if (k0 == e0 && k1 == e1 && k2 == e2) break;
        if (std::min(std::min(m0, m1), m2) > limit) break;
        visit(k0, k1, k2);
        l0 = k0, l1 = k1, l2 = k2;
      }
    }
    // RayKeys appends the end voxel when the list does not end on it.
    if (!stopped && (single || l0 != e0 || l1 != e1 || l2 != e2)) visit(e0, e1, e2);
    ray.hit_occupied = stopped;
    ray.end = static_cast<std::uint32_t>(voxels.size());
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
