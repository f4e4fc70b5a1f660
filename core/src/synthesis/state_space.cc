// State-space sampling: robot states drawn (seeded) or laid on a lattice within the robot's
// limits, mapped to views by forward kinematics. For robots whose reachable views are not a
// sphere around the object: an arm, a turntable, a mobile base. A state is kept when the object
// centre lies within `max_off_axis_deg` of its optical axis and within the distance band, so the
// candidates look at the object; each carries its state, so the planner solves no kinematics.
#include <algorithm>
#include <cmath>
#include <random>

#include "vantage/registry.h"

namespace vantage {
namespace {

class StateSpaceImpl final : public SynthesisMethod {
 public:
  explicit StateSpaceImpl(const ParamValues& values)
      : count_(values.Int("count")),
        seed_(std::uint64_t(values.Int("seed"))),
        lattice_(values.Choice("sampling") == "lattice"),
        max_off_axis_rad_(values.Double("max_off_axis_deg") * M_PI / 180.0),
        min_distance_(values.Double("min_distance")),
        max_distance_(values.Double("max_distance")),
        draws_per_view_(values.Int("draws_per_view")) {}

  StatusOr<std::vector<Pose>> Generate(const SynthesisContext& context,
                                       const StopCheck& stop) const override {
    StatusOr<std::vector<View>> views = GenerateViews(context, stop);
    if (!views.ok()) return views.status();
    std::vector<Pose> poses;
    poses.reserve(views->size());
    for (const View& view : *views) poses.push_back(view.sensor_pose);
    return poses;
  }

  StatusOr<std::vector<View>> GenerateViews(const SynthesisContext& context,
                                            const StopCheck& stop) const override {
    const std::vector<StateVariable> space = context.robot.StateSpace();
    if (space.empty()) {
      return Status::InvalidArgument(
          "synthesis 'state_space' samples the robot's states, and robot '" + context.robot.name() +
          "' has no bounded state space (any pose is a state): use view_sphere, random or "
          "frontier_normals");
    }
    const double max_distance =
        max_distance_ > 0 ? max_distance_ : context.sensor.config().max_depth;
    std::vector<View> views;
    const auto keep = [&](RobotState state) {
      if (!context.robot.IsFeasible(state)) return;
      const Pose pose = context.robot.SensorPose(state);
      const Vec3 to_centre = context.object_center - pose.translation();
      const double distance = to_centre.norm();
      if (distance < std::max(min_distance_, 1e-9) || distance > max_distance) return;
      const double cosine = pose.linear().col(2).dot(to_centre) / distance;
      if (cosine < std::cos(max_off_axis_rad_) - 1e-12) return;
      views.push_back(View{pose, std::move(state)});
    };
    if (lattice_) {
      VANTAGE_RETURN_IF_ERROR(Lattice(space, keep, stop));
    } else {
      VANTAGE_RETURN_IF_ERROR(Random(space, keep, views, stop));
    }
    return views;
  }

 private:
  // Uniform draws until `count` views are kept or count * draws_per_view states were drawn.
  template <typename Keep>
  Status Random(const std::vector<StateVariable>& space, const Keep& keep,
                const std::vector<View>& views, const StopCheck& stop) const {
    // The bits of a 64-bit Mersenne Twister made into [0, 1) here, so draws repeat on any
    // platform (as random.cc).
    std::mt19937_64 engine(seed_);
    // Bounded whatever the parameters: at most ten million states a plan.
    const std::int64_t max_draws = std::min<std::int64_t>(count_ * draws_per_view_, 10'000'000);
    for (std::int64_t draw = 0; draw < max_draws && std::int64_t(views.size()) < count_; ++draw) {
      if (draw % 256 == 255) VANTAGE_RETURN_IF_ERROR(PollStop(stop));
      RobotState state(space.size());
      for (std::size_t i = 0; i < space.size(); ++i) {
        const double unit = double(engine() >> 11) * 0x1.0p-53;
        state[i] = space[i].min + (space[i].max - space[i].min) * unit;
      }
      keep(std::move(state));
    }
    return Status::Ok();
  }

  // n values per variable with n^d <= count: evenly spaced, a wrapping variable's ends not both
  // taken (they are the same pose), one value in the middle when n is 1.
  template <typename Keep>
  Status Lattice(const std::vector<StateVariable>& space, const Keep& keep,
                 const StopCheck& stop) const {
    const std::size_t d = space.size();
    std::int64_t n = std::max<std::int64_t>(
        1, std::int64_t(std::floor(std::pow(double(count_), 1.0 / double(d)) + 1e-9)));
    const auto value = [&](const StateVariable& variable, std::int64_t i) {
      if (n == 1) return 0.5 * (variable.min + variable.max);
      const double t = double(i) / double(variable.wraps ? n : n - 1);
      // Clamped: min + (max - min) can round past max, and the end stop would refuse it.
      return std::clamp(variable.min + (variable.max - variable.min) * t, variable.min,
                        variable.max);
    };
    std::vector<std::int64_t> index(d, 0);
    for (std::int64_t point = 0;; ++point) {
      if (point % 256 == 255) VANTAGE_RETURN_IF_ERROR(PollStop(stop));
      RobotState state(d);
      for (std::size_t i = 0; i < d; ++i) state[i] = value(space[i], index[i]);
      keep(std::move(state));
      std::size_t axis = 0;  // the odometer: the first variable turns fastest
      while (axis < d && ++index[axis] == n) index[axis++] = 0;
      if (axis == d) break;
    }
    return Status::Ok();
  }

  std::int64_t count_;
  std::uint64_t seed_;
  bool lattice_;
  double max_off_axis_rad_;
  double min_distance_;
  double max_distance_;
  std::int64_t draws_per_view_;
};

}  // namespace

SynthesisInfo StateSpaceSynthesis() {
  return {
      "state_space",
      "robot states sampled within the robot's limits (seeded, or a lattice), mapped to views "
      "by forward kinematics; those looking at the object are kept (arm, turntable, base)",
      {ParamSpec::Int("count", 64, 1, 100000, "number of views (lattice: at most)"),
       ParamSpec::Int("seed", 1, 0, 2147483647, "random seed"),
       ParamSpec::Choice("sampling", "random", {"random", "lattice"},
                         "uniform draws, or n evenly spaced values per variable (n^d <= count)"),
       ParamSpec::Double("max_off_axis_deg", 30.0, 0.0, 180.0,
                         "largest angle between the optical axis and the object centre (deg)"),
       ParamSpec::Double("min_distance", 0.0, 0.0, 100.0,
                         "nearest the sensor may be to the object centre (m)"),
       ParamSpec::Double("max_distance", 0.0, 0.0, 100.0,
                         "farthest the sensor may be from the object centre (m); 0: the "
                         "sensor's max depth"),
       ParamSpec::Int("draws_per_view", 200, 1, 100000,
                      "random: states drawn at most per view asked for, then fewer views")},
      [](const ParamValues& values) { return std::make_unique<StateSpaceImpl>(values); }};
}

}  // namespace vantage
