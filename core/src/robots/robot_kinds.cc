// The robot a session's configuration names, and the kinds ListMethods lists.
#include "vantage/robots.h"

namespace vantage {

const char* RobotKindName(RobotKind kind) {
  switch (kind) {
    case RobotKind::kFreeFlyer:
      return "free_flyer";
    case RobotKind::kArm:
      return "arm";
    case RobotKind::kTurntable:
      return "turntable";
    case RobotKind::kMobileBase:
      return "mobile_base";
    case RobotKind::kComposed:
      return "composed";
    case RobotKind::kDrone:
      return "drone";
  }
  return "invalid";
}

StatusOr<std::unique_ptr<Robot>> MakeDrone(const RobotConfig& config);  // drone.cc

namespace {

// A robot whose sensor must stay inside a box: the same robot, with the views outside infeasible.
class SensorBounded final : public Robot {
 public:
  SensorBounded(std::unique_ptr<Robot> robot, const Box& limits)
      : robot_(std::move(robot)), limits_(limits) {}

  std::string name() const override { return robot_->name(); }
  std::vector<StateVariable> StateSpace() const override { return robot_->StateSpace(); }
  std::vector<std::string> StateNames() const override { return robot_->StateNames(); }
  Pose SensorPose(const RobotState& state) const override { return robot_->SensorPose(state); }
  std::optional<RobotState> StateForSensorPose(const Pose& sensor_pose) const override {
    if (!limits_.Contains(sensor_pose.translation())) return std::nullopt;
    std::optional<RobotState> state = robot_->StateForSensorPose(sensor_pose);
    // The reached pose may lie a tolerance away from the requested one: check it too.
    if (state && !IsFeasible(*state)) return std::nullopt;
    return state;
  }
  Pose ReachedSensorPose(const RobotState& state, const Pose& requested) const override {
    return robot_->ReachedSensorPose(state, requested);
  }
  Status ValidateState(const RobotState& state, const std::string& field) const override {
    return robot_->ValidateState(state, field);
  }
  bool IsFeasible(const RobotState& state) const override {
    return robot_->IsFeasible(state) && limits_.Contains(robot_->SensorPose(state).translation());
  }
  double MotionCost(const RobotState& from, const RobotState& to) const override {
    return robot_->MotionCost(from, to);
  }
  std::optional<Pose> FlyingBodyPose(const RobotState& state) const override {
    return robot_->FlyingBodyPose(state);
  }
  const RobotLinks* Links() const override { return robot_->Links(); }
  std::vector<Pose> LinkFrames(const RobotState& state) const override {
    return robot_->LinkFrames(state);
  }
  std::optional<Box> ReachBox() const override { return robot_->ReachBox(); }
  std::optional<RobotState> StateForSensorPoseWhere(
      const Pose& sensor_pose,
      const std::function<bool(const RobotState&)>& accept) const override {
    if (!limits_.Contains(sensor_pose.translation())) return std::nullopt;
    return robot_->StateForSensorPoseWhere(
        sensor_pose, [&](const RobotState& state) { return IsFeasible(state) && accept(state); });
  }

 private:
  std::unique_ptr<Robot> robot_;
  Box limits_;
};

}  // namespace

Box MovementLimits(const RobotConfig& config) {
  if (config.kind == RobotKind::kArm) {
    StatusOr<std::unique_ptr<Robot>> arm = MakeArm(config.arm);
    if (arm.ok() && (*arm)->ReachBox()) return *(*arm)->ReachBox();
  }
  return FlyingLimits(config);
}

StatusOr<std::shared_ptr<const Robot>> MakeRobot(const RobotConfig& config) {
  StatusOr<std::unique_ptr<Robot>> robot = Status::Internal("no robot kind");
  switch (config.kind) {
    case RobotKind::kFreeFlyer: {
      // Its messages already say "robot.".
      VANTAGE_RETURN_IF_ERROR(ValidateFreeFlyerConfig(config));
      if (config.sensor_limits) {
        return Status::InvalidArgument(
            "robot.sensor_limits is for an arm, turntable, mobile_base or composed robot; a free "
            "flyer's position is bounded by robot.position_limits");
      }
      return std::shared_ptr<const Robot>(
          std::make_shared<FreeFlyer>(static_cast<const FreeFlyerConfig&>(config)));
    }
    case RobotKind::kArm:
      robot = MakeArm(config.arm);
      break;
    case RobotKind::kTurntable:
      robot = MakeTurntable(config.turntable);
      break;
    case RobotKind::kMobileBase:
      robot = MakeMobileBase(config.mobile_base);
      break;
    case RobotKind::kComposed:
      robot = MakeComposed(config.composed);
      break;
    case RobotKind::kDrone:
      VANTAGE_RETURN_IF_ERROR(ValidateFreeFlyerConfig(config));
      if (config.sensor_limits) {
        return Status::InvalidArgument(
            "robot.sensor_limits is not for a drone: its geofence is robot.position_limits");
      }
      robot = MakeDrone(config);
      break;
  }
  if (!robot.ok()) {
    const Status& status = robot.status();
    if (status.code() != StatusCode::kInvalidArgument) return status;
    return Status::InvalidArgument("robot." + status.message());
  }
  if (config.sensor_limits) {
    VANTAGE_RETURN_IF_ERROR(ValidateBox(*config.sensor_limits, "robot.sensor_limits"));
    return std::shared_ptr<const Robot>(
        std::make_shared<SensorBounded>(std::move(*robot), *config.sensor_limits));
  }
  return std::shared_ptr<const Robot>(std::move(*robot));
}

std::vector<RobotKindInfo> RobotKinds() {
  return {
      {"free_flyer",
       "a body that takes any pose inside its position limits (a drone, a free-floating sensor)",
       {"x", "y", "z", "qw", "qx", "qy", "qz"},
       {"position_limits: box of the body position", "sensor_mount: the sensor in the body frame",
        "rotation_weight: motion cost per radian"}},
      {"arm",
       "a serial chain from a URDF or DH rows on a fixed base; views by inverse kinematics "
       "(position and optical axis within tolerance, roll free, limits respected)",
       {"one value per joint, base to tip"},
       {"arm.urdf, arm.base_link, arm.tip_link: the URDF's text and the chain's ends",
        "arm.dh, arm.modified_dh: DH rows instead of a URDF",
        "arm.base_pose: the base in the world",
        "arm.sensor_mount: the optical frame in the tip link's",
        "arm.joint_weights: motion cost weights", "arm.tolerance, arm.ik_attempts",
        "sensor_limits: a box the sensor stays in"}},
      {"turntable",
       "the object turns on a table in front of a fixed sensor, optionally on a vertical rail",
       {"table_angle", "rail_height (with a rail)"},
       {"turntable.table_pose: the table frame (turns about its z)",
        "turntable.sensor_pose: the sensor at angle 0",
        "turntable.min_angle, max_angle, continuous", "turntable.rail_min, rail_max, rail_weight",
        "turntable.tolerance", "sensor_limits: a box the sensor stays in"}},
      {"mobile_base",
       "a base driving in the plane, turning about z, with a sensor on an optional mast",
       {"x", "y", "yaw", "mast_height (with a mast)"},
       {"mobile_base.min, max: x and y limits", "mobile_base.mast_min, mast_max",
        "mobile_base.sensor_mount: the optical frame in the base's", "mobile_base.yaw_weight",
        "mobile_base.tolerance", "sensor_limits: a box the sensor stays in"}},
      {"composed",
       "a mobile base carrying an arm; the base is placed reach_m from a view, the arm's inverse "
       "kinematics does the rest",
       {"the base's variables", "then the arm's joints"},
       {"composed.base: a mobile_base (its sensor_mount is the arm's base)",
        "composed.arm: an arm (its base_pose unused)", "composed.reach_m, composed.placements",
        "sensor_limits: a box the sensor stays in"}},
      {"drone",
       "a multirotor: a level body turned by yaw, the camera pitched on a gimbal; needs "
       "navigation.enabled (its stand-off is navigation.body_radius)",
       {"x", "y", "z", "yaw", "pitch"},
       {"position_limits: the geofence", "drone.floor_z: no view or path below it",
        "drone.min_pitch_deg, max_pitch_deg: the gimbal's limits",
        "drone.yaw_weight, drone.pitch_weight: motion cost per radian"}},
  };
}

}  // namespace vantage
