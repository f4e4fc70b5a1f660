// The portable walk: OctoMap's traversal one ray at a time, over the grid's flat arrays.
#include <algorithm>
#include <vector>

#include "simd/dda.h"
#include "simd/ray_walker.h"

namespace vantage::internal {
namespace {

class ScalarViewWalker final : public ViewWalker {
 public:
  explicit ScalarViewWalker(const ViewWalkSetUp& set_up) : set_up_(set_up) {}

  void Trace(const Pose& sensor_pose, RowBand band, ViewTrace* trace,
             const StopCheck* stop) const override {
    const ViewWalkSetUp& s = set_up_;
    trace->Clear();
    const std::size_t width = std::size_t(s.sensor.config().width);
    const Vec3* first = s.sensor.rays().data() + std::size_t(band.first_row) * width;
    const Vec3* last = first + std::size_t(band.rows) * width;
    trace->rays.reserve(std::size_t(last - first));
    const Vec3 origin = sensor_pose.translation();
    const int min_x = s.workspace_min[0], min_y = s.workspace_min[1], min_z = s.workspace_min[2];
    const unsigned span_x = unsigned(s.workspace_max[0] - min_x);
    const unsigned span_y = unsigned(s.workspace_max[1] - min_y);
    const unsigned span_z = unsigned(s.workspace_max[2] - min_z);
    const VoxelClass* classes = &s.grid.ClassData();
    std::vector<TracedVoxel>& voxels = trace->voxels;

    for (const Vec3* sensor_ray = first; sensor_ray != last; ++sensor_ray) {
      if (stop != nullptr && trace->rays.size() % 4096 == 4095 && !PollStop(*stop).ok()) {
        trace->stopped = true;
        return;
      }
      // A vector grows by doubling: half the allowance in use may become all of it.
      if (trace->PassesAllowance(2 * voxels.size())) return;
      const Vec3 direction = sensor_pose.linear() * *sensor_ray;
      TracedRay ray;
      ray.begin = static_cast<std::uint32_t>(voxels.size());
      Vec3 from_d, to_d;
      if (!RaySegment(origin, direction, s.bounds, s.sensor.config().min_depth,
                      s.sensor.config().max_depth, s.resolution, &from_d, &to_d)) {
        ray.end = ray.begin;
        trace->rays.push_back(ray);
        continue;
      }
      // From here on this is PartialModel::RayKeys, that is OctoMap's computeRayKeys plus the
      // end voxel, so that both visit the same voxels.
      const octomap::point3d from(float(from_d.x()), float(from_d.y()), float(from_d.z()));
      const octomap::point3d to(float(to_d.x()), float(to_d.y()), float(to_d.z()));
      DdaRay dda;
      const bool walks = StartDda(from, to, s.resolution, s.resolution_factor, &dda);
      bool stopped = false;
      // Records a voxel the way the reference does: workspace voxels only, stop at occupied.
      const auto visit = [&](const int key[3]) __attribute__((always_inline)) {
        if (unsigned(key[0] - min_x) > span_x || unsigned(key[1] - min_y) > span_y ||
            unsigned(key[2] - min_z) > span_z) {
          return;
        }
        const auto index = static_cast<std::uint32_t>(key[0] + key[1] * s.stride[1] +
                                                      key[2] * s.stride[2] + s.index_offset);
        const VoxelClass voxel_class = classes[index];
        voxels.push_back({index, voxel_class});
        stopped = voxel_class == VoxelClass::kOccupied;
      };
      if (walks) {
        visit(dda.key);
        while (!stopped) {
          dda.Step();
          if (dda.AtEnd() || dda.PastLength()) break;
          visit(dda.key);
        }
      }
      // RayKeys appends the end voxel, which computeRayKeys never lists.
      if (!stopped) visit(dda.end);
      ray.hit_occupied = stopped;
      ray.end = static_cast<std::uint32_t>(voxels.size());
      trace->rays.push_back(ray);
    }
  }

 private:
  ViewWalkSetUp set_up_;
};

class Scalar final : public RayWalker {
 public:
  RayWalk kind() const override { return RayWalk::kScalar; }
  std::unique_ptr<ViewWalker> ForView(const ViewWalkSetUp& set_up) const override {
    return std::make_unique<ScalarViewWalker>(set_up);
  }
  void MarkRayKeys(const octomap::point3d& origin, const MarkedRay* rays, std::size_t count,
                   double resolution, const KeyMap& map) const override {
    const double resolution_factor = 1.0 / resolution;
    for (std::size_t i = 0; i < count; ++i) {
      const MarkedRay& ray = rays[i];
      DdaRay dda;
      if (!StartDda(origin, ray.end, resolution, resolution_factor, &dda)) continue;
      dda.length = std::min(dda.length, ray.stop_after);
      if (ray.advance_to > 0) {
        AdvanceTo(ray.advance_to, &dda);
      } else if (0.0 >= ray.record_from) {
        MarkCell(map, map.Cell(dda.key), 1);
      }
      for (;;) {
        const double entered = dda.NextBorder();
        dda.Step();
        if (dda.AtEnd() || dda.PastLength()) break;
        if (entered >= ray.record_from) MarkCell(map, map.Cell(dda.key), 1);
      }
    }
  }
};

}  // namespace

const RayWalker& ScalarWalker() {
  static const Scalar walker;
  return walker;
}

}  // namespace vantage::internal
