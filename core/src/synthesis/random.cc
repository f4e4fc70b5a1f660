// Random sampling: positions uniform over a spherical shell or a box around the object, each
// looking at the object centre with optional jitter. Seeded, and reproducible on any platform
// (the bits of a 64-bit Mersenne Twister are turned into numbers here, not by <random>'s
// implementation-defined distributions).
#include <cmath>
#include <random>

#include "vantage/registry.h"

namespace vantage {
namespace {

class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double operator()() { return double(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double operator()(double lo, double hi) { return lo + (hi - lo) * (*this)(); }

 private:
  std::mt19937_64 engine_;
};

Vec3 UnitVector(Uniform& uniform) {
  const double z = uniform(-1.0, 1.0);
  const double phi = uniform(0.0, 2.0 * M_PI);
  const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
  return Vec3(ring * std::cos(phi), ring * std::sin(phi), z);
}

class RandomImpl final : public SynthesisMethod {
 public:
  explicit RandomImpl(const ParamValues& values)
      : count_(values.Int("count")),
        seed_(std::uint64_t(values.Int("seed"))),
        shell_(values.Choice("region") == "shell"),
        min_radius_(values.Double("min_radius")),
        max_radius_(std::max(values.Double("max_radius"), values.Double("min_radius"))),
        half_extent_(values.Double("half_extent")),
        jitter_rad_(values.Double("jitter_deg") * M_PI / 180.0) {}

  StatusOr<std::vector<Pose>> Generate(const SynthesisContext& context,
                                       const StopCheck&) const override {
    Uniform uniform(seed_);
    const Vec3& centre = context.object_center;
    std::vector<Pose> poses;
    poses.reserve(std::size_t(count_));
    while (std::int64_t(poses.size()) < count_) {
      Vec3 position;
      if (shell_) {
        // Uniform in volume: the radius's cube is uniform between the bounds' cubes.
        const double lo = std::pow(min_radius_, 3), hi = std::pow(max_radius_, 3);
        position = centre + std::cbrt(uniform(lo, hi)) * UnitVector(uniform);
      } else {
        position = centre + Vec3(uniform(-half_extent_, half_extent_),
                                 uniform(-half_extent_, half_extent_),
                                 uniform(-half_extent_, half_extent_));
      }
      if ((position - centre).norm() < 1e-6) continue;  // no direction to look in
      Pose pose = LookAt(position, centre);
      if (jitter_rad_ > 0) {
        // Tilt the optical axis by up to jitter about a random axis of the image plane.
        const double axis_angle = uniform(0.0, 2.0 * M_PI);
        const Vec3 axis(std::cos(axis_angle), std::sin(axis_angle), 0.0);
        pose.linear() = pose.linear() * Eigen::AngleAxisd(uniform(0.0, jitter_rad_), axis);
      }
      poses.push_back(pose);
    }
    return poses;
  }

 private:
  std::int64_t count_;
  std::uint64_t seed_;
  bool shell_;
  double min_radius_;
  double max_radius_;
  double half_extent_;
  double jitter_rad_;
};

}  // namespace

SynthesisInfo RandomSynthesis() {
  return {"random",
          "views sampled uniformly over a shell or box around the object, looking at it",
          {ParamSpec::Int("count", 64, 1, 100000, "number of views"),
           ParamSpec::Int("seed", 1, 0, 2147483647, "random seed"),
           ParamSpec::Choice("region", "shell", {"shell", "box"}, "where positions are drawn"),
           ParamSpec::Double("min_radius", 0.6, 0.0, 100.0, "shell inner radius (m)"),
           ParamSpec::Double("max_radius", 1.4, 0.0, 100.0,
                             "shell outer radius (m); below min_radius means min_radius"),
           ParamSpec::Double("half_extent", 1.5, 0.01, 100.0, "box half side (m)"),
           ParamSpec::Double("jitter_deg", 0.0, 0.0, 45.0,
                             "largest tilt of the view away from the centre (deg)")},
          [](const ParamValues& values) { return std::make_unique<RandomImpl>(values); }};
}

}  // namespace vantage
