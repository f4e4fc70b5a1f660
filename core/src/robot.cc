#include "vantage/robot.h"

#include <cmath>

namespace vantage {

Pose FreeFlyerConfig::DefaultSensorMount() {
  // Columns: the optical frame's x (right) = body -y, y (down) = body -z, z (forward) = body x.
  Pose mount = Pose::Identity();
  mount.linear() << 0, 0, 1,  //
      -1, 0, 0,               //
      0, -1, 0;
  return mount;
}

Status ValidateFreeFlyerConfig(const FreeFlyerConfig& config) {
  VANTAGE_RETURN_IF_ERROR(ValidateBox(config.position_limits, "robot.position_limits"));
  VANTAGE_RETURN_IF_ERROR(ValidateRigidPose(config.sensor_mount, "robot.sensor_mount"));
  if (!(config.rotation_weight >= 0) || !std::isfinite(config.rotation_weight)) {
    return Status::InvalidArgument("robot.rotation_weight must be >= 0 and finite");
  }
  return Status::Ok();
}

std::vector<std::string> Robot::StateNames() const {
  std::vector<std::string> names;
  for (const StateVariable& variable : StateSpace()) names.push_back(variable.name);
  return names;
}

std::vector<std::string> FreeFlyer::StateNames() const {
  return {"x", "y", "z", "qw", "qx", "qy", "qz"};
}

FreeFlyer::FreeFlyer(FreeFlyerConfig config) : config_(std::move(config)) {}

Pose FreeFlyer::BodyPose(const RobotState& state) {
  return MakePose(Vec3(state[0], state[1], state[2]),
                  Eigen::Quaterniond(state[3], state[4], state[5], state[6]));
}

RobotState FreeFlyer::StateOfBodyPose(const Pose& body_pose) {
  const Vec3 p = body_pose.translation();
  Eigen::Quaterniond q(body_pose.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;  // one sign per rotation, so states compare
  return {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
}

Pose FreeFlyer::SensorPose(const RobotState& state) const {
  return BodyPose(state) * config_.sensor_mount;
}

std::optional<RobotState> FreeFlyer::StateForSensorPose(const Pose& sensor_pose) const {
  return StateOfBodyPose(sensor_pose * config_.sensor_mount.inverse());
}

Status FreeFlyer::ValidateState(const RobotState& state, const std::string& field) const {
  if (state.size() != 7) {
    return Status::InvalidArgument(field + " must have 7 values (x y z qw qx qy qz), got " +
                                   std::to_string(state.size()));
  }
  for (double value : state) {
    if (!std::isfinite(value)) return Status::InvalidArgument(field + " must be finite");
  }
  const double norm = Eigen::Vector4d(state[3], state[4], state[5], state[6]).norm();
  if (std::abs(norm - 1.0) > 1e-3) {
    return Status::InvalidArgument(field + " orientation must be a unit quaternion, norm is " +
                                   std::to_string(norm));
  }
  return Status::Ok();
}

bool FreeFlyer::IsFeasible(const RobotState& state) const {
  if (!ValidateState(state, "state").ok()) return false;
  return config_.position_limits.Contains(Vec3(state[0], state[1], state[2]));
}

double FreeFlyer::MotionCost(const RobotState& from, const RobotState& to) const {
  const Pose a = BodyPose(from);
  const Pose b = BodyPose(to);
  const double translation = (a.translation() - b.translation()).norm();
  const double angle = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
  return translation + config_.rotation_weight * angle;
}

}  // namespace vantage
