// The drone: a level body at x, y, z turned by yaw, the camera pitched on a gimbal at its centre.
// A view's optical axis fixes yaw and pitch; the image's roll is the one a level horizon gives.
#include <cmath>
#include <string>

#include "vantage/robots.h"

namespace vantage {
namespace {

constexpr double kDegree = M_PI / 180.0;

double WrapAngle(double angle) { return std::remainder(angle, 2 * M_PI); }

class Drone final : public Robot {
 public:
  Drone(const RobotConfig& config)
      : limits_(FlyingLimits(config)),
        min_pitch_(config.drone.min_pitch_deg * kDegree),
        max_pitch_(config.drone.max_pitch_deg * kDegree),
        yaw_weight_(config.drone.yaw_weight),
        pitch_weight_(config.drone.pitch_weight) {}

  std::string name() const override { return "drone"; }
  std::vector<StateVariable> StateSpace() const override {
    return {{"x", limits_.min.x(), limits_.max.x(), false},
            {"y", limits_.min.y(), limits_.max.y(), false},
            {"z", limits_.min.z(), limits_.max.z(), false},
            {"yaw", -M_PI, M_PI, true},
            {"pitch", min_pitch_, max_pitch_, false}};
  }
  // The optical frame: z along the axis (yaw, pitch), x to the image's right, level.
  Pose SensorPose(const RobotState& state) const override {
    const double yaw = state[3], pitch = state[4];
    const Vec3 forward(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                       std::sin(pitch));
    const Vec3 right(std::sin(yaw), -std::cos(yaw), 0);
    Pose pose = Pose::Identity();
    pose.linear().col(0) = right;
    pose.linear().col(1) = forward.cross(right);
    pose.linear().col(2) = forward;
    pose.translation() = Vec3(state[0], state[1], state[2]);
    return pose;
  }
  std::optional<RobotState> StateForSensorPose(const Pose& sensor_pose) const override {
    const Vec3 axis = sensor_pose.linear().col(2).normalized();
    const double pitch = std::asin(std::clamp(axis.z(), -1.0, 1.0));
    // Straight down (or up) the axis gives no heading: the image's right axis does.
    const Vec3 right = sensor_pose.linear().col(0);
    const double yaw = std::hypot(axis.x(), axis.y()) > 1e-6 ? std::atan2(axis.y(), axis.x())
                                                             : std::atan2(right.x(), -right.y());
    const Vec3 p = sensor_pose.translation();
    RobotState state{p.x(), p.y(), p.z(), yaw, pitch};
    if (!IsFeasible(state)) return std::nullopt;
    return state;
  }
  // The roll about the axis is the level one, not the requested one.
  Pose ReachedSensorPose(const RobotState& state, const Pose&) const override {
    return SensorPose(state);
  }
  Status ValidateState(const RobotState& state, const std::string& field) const override {
    if (state.size() != 5) {
      return Status::InvalidArgument(field +
                                     " must hold 5 values for a drone (x y z yaw pitch), "
                                     "got " +
                                     std::to_string(state.size()));
    }
    for (double value : state) {
      if (!std::isfinite(value)) return Status::InvalidArgument(field + " must be finite");
    }
    return Status::Ok();
  }
  bool IsFeasible(const RobotState& state) const override {
    return limits_.Contains(Vec3(state[0], state[1], state[2])) && state[4] >= min_pitch_ - 1e-9 &&
           state[4] <= max_pitch_ + 1e-9;
  }
  double MotionCost(const RobotState& from, const RobotState& to) const override {
    return (Vec3(to[0], to[1], to[2]) - Vec3(from[0], from[1], from[2])).norm() +
           yaw_weight_ * std::abs(WrapAngle(to[3] - from[3])) +
           pitch_weight_ * std::abs(to[4] - from[4]);
  }
  // The body is level: its yaw only.
  std::optional<Pose> FlyingBodyPose(const RobotState& state) const override {
    return DroneBodyPose(state);
  }

 private:
  Box limits_;
  double min_pitch_, max_pitch_, yaw_weight_, pitch_weight_;
};

}  // namespace

Pose DroneBodyPose(const RobotState& state) {
  return MakePose(Vec3(state[0], state[1], state[2]),
                  Eigen::Quaterniond(Eigen::AngleAxisd(state[3], Vec3::UnitZ())));
}

Box FlyingLimits(const RobotConfig& config) {
  Box limits = config.position_limits;
  if (config.kind == RobotKind::kDrone && config.drone.floor_z) {
    limits.min.z() = std::max(limits.min.z(), *config.drone.floor_z);
  }
  return limits;
}

StatusOr<std::unique_ptr<Robot>> MakeDrone(const RobotConfig& config) {
  const DroneConfig& drone = config.drone;
  if (!(drone.min_pitch_deg >= -90 && drone.min_pitch_deg <= drone.max_pitch_deg &&
        drone.max_pitch_deg <= 90)) {
    return Status::InvalidArgument(
        "drone.min_pitch_deg and max_pitch_deg must satisfy -90 <= min <= max <= 90");
  }
  if (!(drone.yaw_weight >= 0) || !(drone.pitch_weight >= 0)) {
    return Status::InvalidArgument("drone.yaw_weight and drone.pitch_weight must be >= 0");
  }
  const Box limits = FlyingLimits(config);
  if (drone.floor_z && !(std::isfinite(*drone.floor_z) && *drone.floor_z < limits.max.z())) {
    return Status::InvalidArgument("drone.floor_z must be finite and below position_limits' top");
  }
  return std::unique_ptr<Robot>(std::make_unique<Drone>(config));
}

}  // namespace vantage
