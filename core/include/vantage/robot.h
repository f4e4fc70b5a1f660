// Robots map a state to a sensor pose (H(x) of the paper), check feasibility and give a
// motion cost between states.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vantage/geometry.h"
#include "vantage/status.h"

namespace vantage {

// A robot configuration; its meaning belongs to the robot (a free flyer: x y z qw qx qy qz).
using RobotState = std::vector<double>;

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
