// Robots besides the free flyer: an arm (a kinematic chain from a URDF or from DH parameters),
// a turntable, a mobile base and a base carrying an arm. Each maps its state to the sensor pose,
// finds a state for a requested view (the optical axis and position; the roll about the axis is
// free, since it hardly changes what a view sees), checks limits and prices motion.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/geometry.h"
#include "vantage/robot.h"
#include "vantage/status.h"

namespace vantage {

// How close a reached view must be to the requested one.
struct ViewTolerance {
  double position_m = 1e-3;
  double axis_deg = 0.5;  // between the optical axes
};

// ---- Arms ----------------------------------------------------------------------------------

struct DhJoint {
  // Standard (distal) DH: RotZ(theta) TransZ(d) TransX(a) RotX(alpha). Modified (proximal, Craig):
  // RotX(alpha) TransX(a) RotZ(theta) TransZ(d). theta (revolute) or d (prismatic) is the joint.
  double a = 0;
  double alpha = 0;
  double d = 0;
  double theta = 0;  // the offset of a revolute joint's angle
  bool prismatic = false;
  double min = -M_PI;  // the joint's limits (rad or m)
  double max = M_PI;
};

struct ArmConfig {
  // Exactly one description: a URDF (its text) with the chain's base and tip links, or DH rows.
  std::string urdf;
  std::string base_link;
  std::string tip_link;
  std::vector<DhJoint> dh;
  bool modified_dh = false;
  Pose base_pose = Pose::Identity();     // the chain's base in the world
  Pose sensor_mount = Pose::Identity();  // the optical frame in the tip's (z along the view)
  std::vector<double> joint_weights;     // motion cost: sqrt(sum (w_i dq_i)^2); empty: all 1
  ViewTolerance tolerance;
  int ik_attempts = 8;  // seeds tried per view: the limits' middle, then seeded random states
};

// A chain whose description does not parse, names links that do not exist or holds no joint is
// invalid_argument naming the field (arm.urdf, arm.tip_link, arm.dh[2].min, ...).
StatusOr<std::unique_ptr<Robot>> MakeArm(const ArmConfig& config);

// ---- Turntable -----------------------------------------------------------------------------

struct TurntableConfig {
  // The table's frame in the world: the object turns about its z axis (the world frame is the
  // object's, so turning the table by t moves the sensor by -t about that axis).
  Pose table_pose = Pose::Identity();
  Pose sensor_pose = Pose::Identity();  // the sensor at table angle 0 and rail height 0 (world)
  double min_angle = -M_PI;
  double max_angle = M_PI;
  bool continuous = true;  // the table turns without end: angles wrap
  // A vertical rail moves the sensor along the table axis within [min, max]; both 0: no rail.
  double rail_min = 0;
  double rail_max = 0;
  double rail_weight = 1;  // motion cost: |angle| + rail_weight * |height|
  ViewTolerance tolerance;
};
StatusOr<std::unique_ptr<Robot>> MakeTurntable(const TurntableConfig& config);

// ---- Mobile base ---------------------------------------------------------------------------

struct MobileBaseConfig {
  Vec3 min = Vec3(-5, -5, 0);  // x, y limits of the base; z unused
  Vec3 max = Vec3(5, 5, 0);
  double mast_min = 0;  // a mast lifts the sensor mount by [mast_min, mast_max]; equal: none
  double mast_max = 0;
  Pose sensor_mount = Pose::Identity();  // the optical frame in the base's (at mast height 0)
  double yaw_weight = 0.5;               // cost: distance + yaw_weight * |dyaw| + |dmast|
  ViewTolerance tolerance;
};
StatusOr<std::unique_ptr<Robot>> MakeMobileBase(const MobileBaseConfig& config);

// ---- A base carrying an arm ----------------------------------------------------------------

struct ComposedConfig {
  MobileBaseConfig base;  // its sensor_mount is where the arm's base sits on it
  ArmConfig arm;          // its base_pose is unused: the base carries it
  double reach_m = 0.6;   // how far from a view the base stands when it is placed for one
  int placements = 8;     // base placements tried per view, around the view's axis
};
StatusOr<std::unique_ptr<Robot>> MakeComposed(const ComposedConfig& config);

// ---- Drone ---------------------------------------------------------------------------------

// A multirotor: the body holds itself level and turns about z; the camera hangs on a gimbal at the
// body's centre that pitches it (the horizon stays level in the image). Its geofence is the
// session's robot.position_limits; its stand-off from occupied and unknown space is the
// navigation map's body radius (a drone session needs navigation.enabled).
struct DroneConfig {
  double min_pitch_deg = -90;  // the gimbal's pitch: down is negative
  double max_pitch_deg = 30;
  // No view or path goes below this height (world z); empty: robot.position_limits' floor.
  std::optional<double> floor_z;
  double yaw_weight = 0.1;  // motion cost: distance + yaw_weight * |dyaw| + pitch_weight * ...
  double pitch_weight = 0.05;
};

// The drone's level body at state x y z yaw pitch: its position, turned by yaw.
Pose DroneBodyPose(const RobotState& state);

// ---- A session's robot ----------------------------------------------------------------------

enum class RobotKind { kFreeFlyer, kArm, kTurntable, kMobileBase, kComposed, kDrone };
const char* RobotKindName(RobotKind kind);

// The free flyer's fields (the default robot), or another kind's configuration.
struct RobotConfig : FreeFlyerConfig {
  RobotKind kind = RobotKind::kFreeFlyer;
  ArmConfig arm;
  TurntableConfig turntable;
  MobileBaseConfig mobile_base;
  ComposedConfig composed;
  DroneConfig drone;
  // Where the sensor may be, in the world (above a table top, inside a cell's fence): a state
  // that puts it outside is infeasible. None: wherever the robot reaches. Any kind but the free
  // flyer, whose position_limits already bound it.
  std::optional<Box> sensor_limits;
};

// The configured robot; invalid_argument naming the field under "robot." otherwise.
StatusOr<std::shared_ptr<const Robot>> MakeRobot(const RobotConfig& config);
// Where a robot that flies may be: the position limits, above a drone's floor.
Box FlyingLimits(const RobotConfig& config);
// The box a robot's body moves in, the navigation map's default box: an arm's reach about its
// base, else FlyingLimits.
Box MovementLimits(const RobotConfig& config);

// What ListMethods says of each kind.
struct RobotKindInfo {
  std::string name;
  std::string description;
  std::vector<std::string> state;   // the state's variables, in order
  std::vector<std::string> fields;  // "arm.urdf: the URDF's text", ...
};
std::vector<RobotKindInfo> RobotKinds();

}  // namespace vantage
