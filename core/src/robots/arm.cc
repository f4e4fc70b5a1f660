// An arm: a kinematic chain (URDF or DH) on a base fixed in the world.
#include <cmath>

#include "robots/chain.h"

namespace vantage {
namespace {

class Arm final : public Robot {
 public:
  Arm(robots::Chain chain, const ArmConfig& config)
      : chain_(std::move(chain)),
        base_pose_(config.base_pose),
        weights_(config.joint_weights),
        tolerance_(config.tolerance),
        attempts_(config.ik_attempts),
        reach_(robots::ChainReach(chain_)) {}

  std::string name() const override { return "arm"; }
  std::vector<StateVariable> StateSpace() const override { return chain_.variables(); }
  Pose SensorPose(const RobotState& state) const override {
    return base_pose_ * chain_.Forward(state);
  }
  std::optional<RobotState> StateForSensorPose(const Pose& sensor_pose) const override {
    return chain_.Inverse(base_pose_.inverse() * sensor_pose, tolerance_, attempts_);
  }
  std::optional<RobotState> StateForSensorPoseWhere(
      const Pose& sensor_pose,
      const std::function<bool(const RobotState&)>& accept) const override {
    return chain_.InverseWhere(base_pose_.inverse() * sensor_pose, tolerance_, attempts_, accept);
  }
  const RobotLinks* Links() const override { return &chain_.links(); }
  std::optional<Box> ReachBox() const override {
    const Vec3 base = base_pose_.translation();
    return Box{base - Vec3::Constant(reach_), base + Vec3::Constant(reach_)};
  }
  std::vector<Pose> LinkFrames(const RobotState& state) const override {
    std::vector<Pose> frames = chain_.Frames(state);
    for (Pose& frame : frames) frame = base_pose_ * frame;
    return frames;
  }
  Pose ReachedSensorPose(const RobotState& state, const Pose&) const override {
    return SensorPose(state);
  }
  Status ValidateState(const RobotState& state, const std::string& field) const override {
    if (state.size() != chain_.joints()) {
      return Status::InvalidArgument(field + " must have " + std::to_string(chain_.joints()) +
                                     " joint values, got " + std::to_string(state.size()));
    }
    for (double value : state) {
      if (!std::isfinite(value)) return Status::InvalidArgument(field + " must be finite");
    }
    return Status::Ok();
  }
  bool IsFeasible(const RobotState& state) const override { return chain_.WithinLimits(state); }
  double MotionCost(const RobotState& from, const RobotState& to) const override {
    return robots::JointDistance(chain_.variables(), weights_, from, to);
  }

 private:
  robots::Chain chain_;
  Pose base_pose_;
  std::vector<double> weights_;
  ViewTolerance tolerance_;
  int attempts_;
  double reach_;
};

}  // namespace

StatusOr<std::unique_ptr<Robot>> MakeArm(const ArmConfig& config) {
  StatusOr<robots::Chain> chain = robots::Chain::Make(config, "arm");
  if (!chain.ok()) return chain.status();
  return std::unique_ptr<Robot>(std::make_unique<Arm>(std::move(*chain), config));
}

}  // namespace vantage
