// View sphere: views on a sphere around the object centre (a Fibonacci lattice, so any count
// spreads evenly), each looking at the centre. Its radius is given, or fitted to the workspace and
// the sensor: near enough that the workspace fills the view, so the rays fall densely on it.
#include <algorithm>
#include <cmath>

#include "vantage/registry.h"

namespace vantage {
namespace {

// The margin measured best on the benchmark's 27 objects at 0.4 m (4.27 views to 95 % against
// 4.30 without it, the Stanford objects as from 1 m) and 0.2 m, the ray spacing at 0.8 m.
constexpr double kFitMargin = 1.2;
constexpr double kRaySpacingInVoxels = 0.75;

}  // namespace

double FittedViewSphereRadius(const SynthesisContext& context) {
  const SensorConfig& sensor = context.sensor.config();
  const double half_edge = 0.5 * context.model.WorkspaceBounds().Size().maxCoeff();
  const double degrees = M_PI / 180.0;
  const double half_fov =
      0.5 * std::min(sensor.horizontal_fov_deg, sensor.vertical_fov_deg) * degrees;
  const double ray_angle =
      std::max(sensor.horizontal_fov_deg / sensor.width, sensor.vertical_fov_deg / sensor.height) *
      degrees;
  const double dense = kRaySpacingInVoxels * context.model.resolution() / ray_angle;
  const double fitted = std::min(kFitMargin * half_edge / std::tan(half_fov), dense);
  return std::clamp(fitted, sensor.min_depth + half_edge,
                    std::max(sensor.min_depth + half_edge, sensor.max_depth));
}

namespace {

class ViewSphereImpl final : public SynthesisMethod {
 public:
  ViewSphereImpl(double radius, std::int64_t count, double min_elevation_deg)
      : radius_(radius), count_(count), min_elevation_deg_(min_elevation_deg) {}

  StatusOr<std::vector<Pose>> Generate(const SynthesisContext& context,
                                       const StopCheck&) const override {
    const double radius = radius_ > 0 ? radius_ : FittedViewSphereRadius(context);
    // The lattice covers the cap above min_elevation: z from sin(min_elevation) to 1.
    std::vector<Pose> poses;
    for (const Vec3& direction :
         FibonacciDirections(count_, std::sin(min_elevation_deg_ * M_PI / 180.0))) {
      poses.push_back(LookAt(context.object_center + radius * direction, context.object_center));
    }
    return poses;
  }

 private:
  double radius_;
  std::int64_t count_;
  double min_elevation_deg_;
};

}  // namespace

SynthesisInfo ViewSphereSynthesis() {
  return {"view_sphere",
          "views equidistant from the object centre (Fibonacci lattice), looking at it",
          {ParamSpec::Double(
               "radius", 0.0, 0.0, 100.0,
               "sphere radius (m); 0 (the default): fitted, the distance at which the workspace's "
               "longest edge, a fifth more for margin, spans the sensor's narrower field of view, "
               "but no farther than where its rays fall 3/4 of a voxel apart"),
           ParamSpec::Int("count", 64, 1, 100000, "number of views"),
           ParamSpec::Double("min_elevation_deg", -90.0, -90.0, 89.0,
                             "lowest elevation above the centre's horizontal plane (deg)")},
          [](const ParamValues& values) {
            return std::make_unique<ViewSphereImpl>(values.Double("radius"), values.Int("count"),
                                                    values.Double("min_elevation_deg"));
          }};
}

}  // namespace vantage
