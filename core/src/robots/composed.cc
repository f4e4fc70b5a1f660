// A mobile base carrying an arm, as VPL's composed robot: the state is the base's, then the arm's
// joints. For a view the base is placed at reach_m from it, facing it, from several directions
// around it; the arm's inverse kinematics does the rest.
#include <cmath>

#include "robots/base.h"
#include "robots/chain.h"

namespace vantage {
namespace {

class Composed final : public Robot {
 public:
  Composed(const ComposedConfig& config, robots::Chain arm)
      : config_(config), base_(config.base), arm_(std::move(arm)) {}

  std::string name() const override { return "composed"; }
  std::vector<StateVariable> StateSpace() const override {
    std::vector<StateVariable> space = base_.variables();
    for (const StateVariable& joint : arm_.variables()) space.push_back(joint);
    return space;
  }
  Pose SensorPose(const RobotState& state) const override {
    const std::vector<double> joints(state.begin() + long(base_.size()), state.end());
    return base_.Frame(state.data()) * config_.base.sensor_mount * arm_.Forward(joints);
  }
  std::optional<RobotState> StateForSensorPose(const Pose& sensor_pose) const override {
    const Vec3 axis = sensor_pose.linear().col(2);
    const double heading = std::atan2(axis.y(), axis.x());
    const Vec3 view = sensor_pose.translation();
    for (int k = 0; k < config_.placements; ++k) {
      // Behind the view first, then alternately to either side.
      const double offset = (k % 2 == 0 ? 1 : -1) * ((k + 1) / 2) * (M_PI / config_.placements);
      const double direction = heading + offset;
      std::vector<double> state = {view.x() - config_.reach_m * std::cos(direction),
                                   view.y() - config_.reach_m * std::sin(direction),
                                   std::remainder(direction, 2 * M_PI)};
      if (base_.has_mast()) state.push_back(0.5 * (config_.base.mast_min + config_.base.mast_max));
      if (!base_.WithinLimits(state.data())) continue;
      const Pose arm_base = base_.Frame(state.data()) * config_.base.sensor_mount;
      const std::optional<std::vector<double>> joints = arm_.Inverse(
          arm_base.inverse() * sensor_pose, config_.arm.tolerance, config_.arm.ik_attempts);
      if (!joints) continue;
      state.insert(state.end(), joints->begin(), joints->end());
      return state;
    }
    return std::nullopt;
  }
  Pose ReachedSensorPose(const RobotState& state, const Pose&) const override {
    return SensorPose(state);
  }
  Status ValidateState(const RobotState& state, const std::string& field) const override {
    const std::size_t size = base_.size() + arm_.joints();
    if (state.size() != size) {
      return Status::InvalidArgument(field + " must have " + std::to_string(size) +
                                     " values (the base's, then the arm's joints), got " +
                                     std::to_string(state.size()));
    }
    for (double value : state) {
      if (!std::isfinite(value)) return Status::InvalidArgument(field + " must be finite");
    }
    return Status::Ok();
  }
  bool IsFeasible(const RobotState& state) const override {
    if (state.size() != base_.size() + arm_.joints()) return false;
    const std::vector<double> joints(state.begin() + long(base_.size()), state.end());
    return base_.WithinLimits(state.data()) && arm_.WithinLimits(joints);
  }
  double MotionCost(const RobotState& from, const RobotState& to) const override {
    const std::vector<double> a(from.begin() + long(base_.size()), from.end());
    const std::vector<double> b(to.begin() + long(base_.size()), to.end());
    return base_.Cost(from.data(), to.data()) +
           robots::JointDistance(arm_.variables(), config_.arm.joint_weights, a, b);
  }

 private:
  ComposedConfig config_;
  robots::BaseKinematics base_;
  robots::Chain arm_;
};

}  // namespace

StatusOr<std::unique_ptr<Robot>> MakeComposed(const ComposedConfig& config) {
  VANTAGE_RETURN_IF_ERROR(robots::BaseKinematics::Validate(config.base, "composed.base"));
  if (!(config.reach_m > 0) || !std::isfinite(config.reach_m)) {
    return Status::InvalidArgument("composed.reach_m must be > 0");
  }
  if (config.placements < 1 || config.placements > 64) {
    return Status::InvalidArgument("composed.placements must be in [1, 64]");
  }
  StatusOr<robots::Chain> arm = robots::Chain::Make(config.arm, "composed.arm");
  if (!arm.ok()) return arm.status();
  return std::unique_ptr<Robot>(std::make_unique<Composed>(config, std::move(*arm)));
}

}  // namespace vantage
