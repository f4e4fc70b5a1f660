// A mobile base with a sensor on a mast: x, y, yaw (+ mast height).
#include <cmath>

#include "robots/base.h"
#include "robots/chain.h"

namespace vantage {
namespace robots {

Status BaseKinematics::Validate(const MobileBaseConfig& config, const std::string& field) {
  for (double value : {config.min.x(), config.min.y(), config.max.x(), config.max.y(),
                       config.mast_min, config.mast_max, config.yaw_weight}) {
    if (!std::isfinite(value)) return Status::InvalidArgument(field + " values must be finite");
  }
  if (!(config.min.x() <= config.max.x()) || !(config.min.y() <= config.max.y())) {
    return Status::InvalidArgument(field + ".min must be <= max in x and y");
  }
  if (!(config.mast_min <= config.mast_max)) {
    return Status::InvalidArgument(field + ".mast_min must be <= mast_max");
  }
  if (!(config.yaw_weight >= 0)) return Status::InvalidArgument(field + ".yaw_weight must be >= 0");
  VANTAGE_RETURN_IF_ERROR(CheckTolerance(config.tolerance, field + ".tolerance"));
  return ValidateRigidPose(config.sensor_mount, field + ".sensor_mount");
}

std::vector<StateVariable> BaseKinematics::variables() const {
  std::vector<StateVariable> space = {{"base_x", config_.min.x(), config_.max.x(), false},
                                      {"base_y", config_.min.y(), config_.max.y(), false},
                                      {"base_yaw", -M_PI, M_PI, true}};
  if (has_mast()) space.push_back({"mast_height", config_.mast_min, config_.mast_max, false});
  return space;
}

Pose BaseKinematics::Frame(const double* state) const {
  Pose base = Pose::Identity();
  base.linear() = Eigen::AngleAxisd(state[2], Vec3::UnitZ()).toRotationMatrix();
  base.translation() = Vec3(state[0], state[1], has_mast() ? state[3] : 0.0);
  return base;
}

bool BaseKinematics::WithinLimits(const double* state) const {
  for (std::size_t i = 0; i < size(); ++i) {
    if (!std::isfinite(state[i])) return false;
  }
  if (state[0] < config_.min.x() || state[0] > config_.max.x()) return false;
  if (state[1] < config_.min.y() || state[1] > config_.max.y()) return false;
  return !has_mast() || (state[3] >= config_.mast_min && state[3] <= config_.mast_max);
}

double BaseKinematics::Cost(const double* from, const double* to) const {
  const double distance = std::hypot(to[0] - from[0], to[1] - from[1]);
  const double turn = std::abs(std::remainder(to[2] - from[2], 2 * M_PI));
  const double lift = has_mast() ? std::abs(to[3] - from[3]) : 0.0;
  return distance + config_.yaw_weight * turn + lift;
}

std::optional<std::vector<double>> BaseKinematics::Solve(const Pose& mount,
                                                         const Pose& target) const {
  const Vec3 mount_axis = mount.linear().col(2), target_axis = target.linear().col(2);
  const double mount_horizontal = std::hypot(mount_axis.x(), mount_axis.y());
  const double target_horizontal = std::hypot(target_axis.x(), target_axis.y());
  double yaw = 0;
  if (mount_horizontal > 1e-9 && target_horizontal > 1e-9) {
    yaw = std::remainder(
        std::atan2(target_axis.y(), target_axis.x()) - std::atan2(mount_axis.y(), mount_axis.x()),
        2 * M_PI);
  }
  const Vec3 offset = Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * mount.translation();
  const Vec3 to = target.translation();
  std::vector<double> state = {to.x() - offset.x(), to.y() - offset.y(), yaw};
  if (has_mast()) state.push_back(to.z() - offset.z());
  if (!WithinLimits(state.data())) return std::nullopt;
  if (!ViewWithin(Frame(state.data()) * mount, target, config_.tolerance)) return std::nullopt;
  return state;
}

}  // namespace robots

namespace {

class MobileBase final : public Robot {
 public:
  explicit MobileBase(const MobileBaseConfig& config)
      : base_(config), mount_(config.sensor_mount) {}

  std::string name() const override { return "mobile_base"; }
  std::vector<StateVariable> StateSpace() const override { return base_.variables(); }
  Pose SensorPose(const RobotState& state) const override {
    return base_.Frame(state.data()) * mount_;
  }
  std::optional<RobotState> StateForSensorPose(const Pose& sensor_pose) const override {
    return base_.Solve(mount_, sensor_pose);
  }
  Pose ReachedSensorPose(const RobotState& state, const Pose&) const override {
    return SensorPose(state);
  }
  Status ValidateState(const RobotState& state, const std::string& field) const override {
    if (state.size() != base_.size()) {
      return Status::InvalidArgument(field + " must have " + std::to_string(base_.size()) +
                                     " values (x, y, yaw" + (base_.has_mast() ? ", mast)" : ")") +
                                     ", got " + std::to_string(state.size()));
    }
    for (double value : state) {
      if (!std::isfinite(value)) return Status::InvalidArgument(field + " must be finite");
    }
    return Status::Ok();
  }
  bool IsFeasible(const RobotState& state) const override {
    return state.size() == base_.size() && base_.WithinLimits(state.data());
  }
  double MotionCost(const RobotState& from, const RobotState& to) const override {
    return base_.Cost(from.data(), to.data());
  }

 private:
  robots::BaseKinematics base_;
  Pose mount_;
};

}  // namespace

StatusOr<std::unique_ptr<Robot>> MakeMobileBase(const MobileBaseConfig& config) {
  VANTAGE_RETURN_IF_ERROR(robots::BaseKinematics::Validate(config, "mobile_base"));
  return std::unique_ptr<Robot>(std::make_unique<MobileBase>(config));
}

}  // namespace vantage
