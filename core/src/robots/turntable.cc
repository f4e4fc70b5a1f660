// A turntable: the object turns on a table in front of a fixed sensor, which a vertical rail may
// raise. The model lives in the object's frame, so a table turned by t is the sensor moved by -t
// about the table's axis.
#include <cmath>

#include "robots/chain.h"

namespace vantage {
namespace {

class Turntable final : public Robot {
 public:
  explicit Turntable(const TurntableConfig& config)
      : config_(config), sensor_in_table_(config.table_pose.inverse() * config.sensor_pose) {}

  bool has_rail() const { return config_.rail_min != config_.rail_max; }
  std::string name() const override { return "turntable"; }
  std::vector<StateVariable> StateSpace() const override {
    std::vector<StateVariable> space = {
        {"table_angle", config_.continuous ? -M_PI : config_.min_angle,
         config_.continuous ? M_PI : config_.max_angle, config_.continuous}};
    if (has_rail()) space.push_back({"rail_height", config_.rail_min, config_.rail_max, false});
    return space;
  }
  Pose SensorPose(const RobotState& state) const override {
    const double height = has_rail() ? state[1] : 0.0;
    Pose moved = Pose::Identity();
    moved.linear() = Eigen::AngleAxisd(-state[0], Vec3::UnitZ()).toRotationMatrix();
    moved.translation() = Vec3(0, 0, height);
    return config_.table_pose * moved * sensor_in_table_;
  }
  std::optional<RobotState> StateForSensorPose(const Pose& sensor_pose) const override {
    const Pose target = config_.table_pose.inverse() * sensor_pose;
    const Vec3 from = sensor_in_table_.translation(), to = target.translation();
    // The angle that turns the sensor's bearing (or, on the axis, its optical axis) onto the
    // target's; the rail makes up the height.
    Vec3 a = from, b = to;
    if (Eigen::Vector2d(a.x(), a.y()).norm() < 1e-9) {
      a = sensor_in_table_.linear().col(2);
      b = target.linear().col(2);
    }
    double angle = std::remainder(std::atan2(a.y(), a.x()) - std::atan2(b.y(), b.x()), 2 * M_PI);
    // A table with end stops takes the turn of this angle that lies above its lower stop.
    if (!config_.continuous) {
      angle += 2 * M_PI * std::ceil((config_.min_angle - angle) / (2 * M_PI));
    }
    RobotState state = {angle};
    if (has_rail()) state.push_back(to.z() - from.z());
    if (!IsFeasible(state) ||
        !robots::ViewWithin(SensorPose(state), sensor_pose, config_.tolerance)) {
      return std::nullopt;
    }
    return state;
  }
  Pose ReachedSensorPose(const RobotState& state, const Pose&) const override {
    return SensorPose(state);
  }
  Status ValidateState(const RobotState& state, const std::string& field) const override {
    const std::size_t size = has_rail() ? 2 : 1;
    if (state.size() != size) {
      return Status::InvalidArgument(
          field + " must have " + std::to_string(size) +
          (has_rail() ? " values (table angle, rail height)" : " value (table angle)") + ", got " +
          std::to_string(state.size()));
    }
    for (double value : state) {
      if (!std::isfinite(value)) return Status::InvalidArgument(field + " must be finite");
    }
    return Status::Ok();
  }
  bool IsFeasible(const RobotState& state) const override {
    if (!ValidateState(state, "state").ok()) return false;
    if (!config_.continuous && (state[0] < config_.min_angle || state[0] > config_.max_angle)) {
      return false;
    }
    return !has_rail() || (state[1] >= config_.rail_min && state[1] <= config_.rail_max);
  }
  double MotionCost(const RobotState& from, const RobotState& to) const override {
    double turn = to[0] - from[0];
    if (config_.continuous) turn = std::remainder(turn, 2 * M_PI);
    const double rise = has_rail() ? std::abs(to[1] - from[1]) : 0.0;
    return std::abs(turn) + config_.rail_weight * rise;
  }

 private:
  TurntableConfig config_;
  Pose sensor_in_table_;
};

}  // namespace

StatusOr<std::unique_ptr<Robot>> MakeTurntable(const TurntableConfig& config) {
  VANTAGE_RETURN_IF_ERROR(ValidateRigidPose(config.table_pose, "turntable.table_pose"));
  VANTAGE_RETURN_IF_ERROR(ValidateRigidPose(config.sensor_pose, "turntable.sensor_pose"));
  if (!config.continuous && !(config.min_angle <= config.max_angle)) {
    return Status::InvalidArgument("turntable.min_angle must be <= max_angle");
  }
  if (!(config.rail_min <= config.rail_max) || !std::isfinite(config.rail_min) ||
      !std::isfinite(config.rail_max)) {
    return Status::InvalidArgument("turntable.rail_min must be <= rail_max, both finite");
  }
  if (!(config.rail_weight >= 0) || !std::isfinite(config.rail_weight)) {
    return Status::InvalidArgument("turntable.rail_weight must be >= 0 and finite");
  }
  VANTAGE_RETURN_IF_ERROR(robots::CheckTolerance(config.tolerance, "turntable.tolerance"));
  return std::unique_ptr<Robot>(std::make_unique<Turntable>(config));
}

}  // namespace vantage
