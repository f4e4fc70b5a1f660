// View sphere: views on a sphere around the object centre (a Fibonacci lattice, so any count
// spreads evenly), each looking at the centre.
#include <cmath>

#include "vantage/registry.h"

namespace vantage {
namespace {

class ViewSphereImpl final : public SynthesisMethod {
 public:
  ViewSphereImpl(double radius, std::int64_t count, double min_elevation_deg)
      : radius_(radius), count_(count), min_elevation_deg_(min_elevation_deg) {}

  StatusOr<std::vector<Pose>> Generate(const SynthesisContext& context,
                                       const StopCheck&) const override {
    // The lattice covers the cap above min_elevation: z from sin(min_elevation) to 1.
    std::vector<Pose> poses;
    for (const Vec3& direction :
         FibonacciDirections(count_, std::sin(min_elevation_deg_ * M_PI / 180.0))) {
      poses.push_back(LookAt(context.object_center + radius_ * direction, context.object_center));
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
          {ParamSpec::Double("radius", 1.0, 0.01, 100.0, "sphere radius (m)"),
           ParamSpec::Int("count", 64, 1, 100000, "number of views"),
           ParamSpec::Double("min_elevation_deg", -90.0, -90.0, 89.0,
                             "lowest elevation above the centre's horizontal plane (deg)")},
          [](const ParamValues& values) {
            return std::make_unique<ViewSphereImpl>(values.Double("radius"), values.Int("count"),
                                                    values.Double("min_elevation_deg"));
          }};
}

}  // namespace vantage
