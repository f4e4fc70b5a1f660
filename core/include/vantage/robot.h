// Robots map a state to a sensor pose (H(x) of the paper), check feasibility and give a
// motion cost between states.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vantage/geometry.h"
#include "vantage/status.h"

namespace vantage {

// A robot configuration; its meaning belongs to the robot (a free flyer: x y z qw qx qy qz).
using RobotState = std::vector<double>;

// One collision shape of a robot's link (a URDF <collision> element), fixed in the link's frame.
struct LinkShape {
  enum class Type { kBox, kSphere, kCylinder, kMesh };
  Type type = Type::kSphere;
  std::size_t frame = 0;           // index into RobotLinks::frames and Robot::LinkFrames
  Pose origin = Pose::Identity();  // in the link frame; a cylinder's axis is its z, centred
  Vec3 size = Vec3::Zero();        // a box's edges; a mesh's scale
  double radius = 0;               // a sphere's, a cylinder's
  double length = 0;               // a cylinder's
  std::string mesh;                // a mesh's file name, as the URDF gives it
};

// The links of a robot whose body is not one rigid shape (an arm), for collision checks: one
// frame per link along the chain, base first, and the shapes the URDF gives them.
struct RobotLinks {
  std::vector<std::string> frames;  // link names; LinkFrames gives their poses
  std::vector<LinkShape> shapes;
  // The revolute joints' indices into the state (a turn of one sweeps its links round).
  std::vector<bool> revolute;
};

// One variable of a robot's state, for sampling its state space.
struct StateVariable {
  std::string name;
  double min = 0;
  double max = 0;
  bool wraps = false;  // an angle without end stops: min and max are the same pose
};

class Robot {
 public:
  virtual ~Robot() = default;
  virtual std::string name() const = 0;
  // The state's variables with their limits; empty for a robot whose states are not sampled
  // (the free flyer: any pose).
  virtual std::vector<StateVariable> StateSpace() const { return {}; }
  // The state's variable names, in order, as answers label robot states (StateSpace's names by
  // default).
  virtual std::vector<std::string> StateNames() const;
  // H(x): the sensor-to-world transform at state x. The state must be well-formed.
  virtual Pose SensorPose(const RobotState& state) const = 0;
  // A state that puts the sensor at `sensor_pose`, if the robot can reach one.
  virtual std::optional<RobotState> StateForSensorPose(const Pose& sensor_pose) const = 0;
  // The sensor pose that state (from StateForSensorPose(requested)) gives: `requested` for a robot
  // that reaches views exactly, the reached pose for one that meets the position and optical axis
  // within tolerances and picks its own roll about the axis.
  virtual Pose ReachedSensorPose(const RobotState& state, const Pose& requested) const {
    (void)state;
    return requested;
  }
  // OK when the state is well-formed; invalid_argument naming `field` otherwise.
  virtual Status ValidateState(const RobotState& state, const std::string& field) const = 0;
  // Within the robot's limits.
  virtual bool IsFeasible(const RobotState& state) const = 0;
  // Cost of moving between two states (>= 0).
  virtual double MotionCost(const RobotState& from, const RobotState& to) const = 0;
  // The pose of a body that flies through a navigation map (a free flyer's); empty for a robot
  // that does not fly. The state must be well-formed.
  virtual std::optional<Pose> FlyingBodyPose(const RobotState& state) const {
    (void)state;
    return std::nullopt;
  }
  // A box every point of the robot's links stays in (an arm's reach about its base); empty for a
  // robot without Links().
  virtual std::optional<Box> ReachBox() const { return std::nullopt; }
  // An arm's links; empty for a robot that is not checked link by link.
  virtual const RobotLinks* Links() const { return nullptr; }
  // The world poses of Links()->frames at `state` (well-formed).
  virtual std::vector<Pose> LinkFrames(const RobotState& state) const {
    (void)state;
    return {};
  }
  // A state for the view at `sensor_pose` that `accept` takes, trying the robot's other
  // solutions (an arm's other inverse kinematics seeds); empty when none is taken.
  virtual std::optional<RobotState> StateForSensorPoseWhere(
      const Pose& sensor_pose, const std::function<bool(const RobotState&)>& accept) const {
    std::optional<RobotState> state = StateForSensorPose(sensor_pose);
    if (state && !accept(*state)) state.reset();
    return state;
  }
};

struct FreeFlyerConfig {
  // Limits of the body position (world frame).
  Box position_limits{Vec3(-3, -3, -3), Vec3(3, 3, 3)};
  // Sensor pose in the body frame (x forward, y left, z up). The default turns the optical
  // frame (z forward, x right, y down) to look along the body's x axis.
  Pose sensor_mount = DefaultSensorMount();
  // Motion cost = translation (m) + rotation_weight * rotation angle (rad).
  double rotation_weight = 0.1;

  static Pose DefaultSensorMount();
};

Status ValidateFreeFlyerConfig(const FreeFlyerConfig& config);

// A body that can take any pose inside its position limits.
class FreeFlyer final : public Robot {
 public:
  explicit FreeFlyer(FreeFlyerConfig config = {});

  const FreeFlyerConfig& config() const { return config_; }
  std::string name() const override { return "free_flyer"; }
  std::vector<std::string> StateNames() const override;
  Pose SensorPose(const RobotState& state) const override;
  std::optional<RobotState> StateForSensorPose(const Pose& sensor_pose) const override;
  Status ValidateState(const RobotState& state, const std::string& field) const override;
  bool IsFeasible(const RobotState& state) const override;
  double MotionCost(const RobotState& from, const RobotState& to) const override;
  std::optional<Pose> FlyingBodyPose(const RobotState& state) const override {
    return BodyPose(state);
  }

  static Pose BodyPose(const RobotState& state);
  static RobotState StateOfBodyPose(const Pose& body_pose);

 private:
  FreeFlyerConfig config_;
};

}  // namespace vantage
