// Robots with known answers: the UR5's published DH table (forward kinematics at the zero pose,
// the DH product by hand, a URDF written from the table and the modified-DH form all agree),
// inverse kinematics round trips on 1000 reachable views, limits, and the turntable, mobile base
// and composed robot by hand.
#include "vantage/robots.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "ur5.h"

namespace vantage {
namespace {

using test::kA;
using test::kAlpha;
using test::kD;
using test::Ur5Dh;
using test::Ur5FromUrdf;
using test::Ur5Urdf;
using ::testing::HasSubstr;

// The DH product by hand.
Pose DhProduct(const std::vector<double>& q) {
  Pose pose = Pose::Identity();
  for (int i = 0; i < 6; ++i) {
    Pose row = Pose::Identity();
    row.linear() = (Eigen::AngleAxisd(q[std::size_t(i)], Vec3::UnitZ()) *
                    Eigen::AngleAxisd(kAlpha[i], Vec3::UnitX()))
                       .toRotationMatrix();
    row.translation() = Eigen::AngleAxisd(q[std::size_t(i)], Vec3::UnitZ()) * Vec3(kA[i], 0, kD[i]);
    pose = pose * row;
  }
  return pose;
}

std::vector<double> RandomJoints(std::mt19937& random, double limit = M_PI) {
  std::uniform_real_distribution<double> angle(-limit, limit);
  std::vector<double> q(6);
  for (double& value : q) value = angle(random);
  return q;
}

TEST(Arm, Ur5ForwardKinematicsMatchesItsPublishedTable) {
  const auto arm = MakeArm(Ur5Dh()).value();
  // All joints at zero: the flange at (a2 + a3, -(d4 + d6), d1 - d5).
  const Pose home = arm->SensorPose(std::vector<double>(6, 0.0));
  EXPECT_NEAR(home.translation().x(), -0.81725, 1e-12);
  EXPECT_NEAR(home.translation().y(), -0.19145, 1e-12);
  EXPECT_NEAR(home.translation().z(), -0.005491, 1e-12);
  const auto urdf = MakeArm(Ur5FromUrdf()).value();
  ArmConfig modified;
  modified.modified_dh = true;
  for (int i = 0; i < 6; ++i) {
    // Craig's rows: RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i).
    DhJoint row;
    row.a = i == 0 ? 0 : kA[i - 1];
    row.alpha = i == 0 ? 0 : kAlpha[i - 1];
    row.d = kD[i];
    row.min = -2 * M_PI, row.max = 2 * M_PI;
    modified.dh.push_back(row);
  }
  modified.sensor_mount.translation() = Vec3(kA[5], 0, 0);  // the last row's TransX(a6)
  const auto craig = MakeArm(modified).value();
  std::mt19937 random(7);
  for (int trial = 0; trial < 100; ++trial) {
    const std::vector<double> q = RandomJoints(random);
    const Pose expected = DhProduct(q);
    for (const Robot* robot : {arm.get(), urdf.get(), craig.get()}) {
      EXPECT_LT((robot->SensorPose(q).matrix() - expected.matrix()).norm(), 1e-12);
    }
  }
}

TEST(Arm, InverseKinematicsRoundTripsReachableViews) {
  const auto arm = MakeArm(Ur5FromUrdf()).value();
  std::mt19937 random(11);
  int solved = 0;
  double worst_position = 0, worst_axis_deg = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Pose target = arm->SensorPose(RandomJoints(random));
    const std::optional<RobotState> state = arm->StateForSensorPose(target);
    if (!state) continue;
    ++solved;
    ASSERT_TRUE(arm->IsFeasible(*state));
    const Pose reached = arm->SensorPose(*state);
    worst_position =
        std::max(worst_position, (reached.translation() - target.translation()).norm());
    worst_axis_deg = std::max(
        worst_axis_deg,
        std::acos(std::min(1.0, reached.linear().col(2).dot(target.linear().col(2)))) * 180 / M_PI);
  }
  std::printf("IK: %d of 1000 reachable views solved, worst %.1e m and %.1e degrees\n", solved,
              worst_position, worst_axis_deg);
  EXPECT_GE(solved, 990);
  EXPECT_LE(worst_position, 1e-3);
  EXPECT_LE(worst_axis_deg, 0.5);
}

TEST(Arm, UnreachableViewsAndLimitsAreInfeasible) {
  const auto arm = MakeArm(Ur5Dh(M_PI / 2)).value();
  // 3 m away: beyond the arm's 0.95 m reach.
  EXPECT_FALSE(arm->StateForSensorPose(LookAt({3, 0, 0.5}, {4, 0, 0.5})).has_value());
  std::vector<double> beyond(6, 0.0);
  beyond[2] = 1.7;  // past pi/2
  EXPECT_FALSE(arm->IsFeasible(beyond));
  EXPECT_TRUE(arm->IsFeasible(std::vector<double>(6, 0.3)));
  // Whatever IK finds stays inside the limits.
  std::mt19937 random(3);
  int solved = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const std::optional<RobotState> state =
        arm->StateForSensorPose(arm->SensorPose(RandomJoints(random, M_PI / 2)));
    if (!state) continue;
    ++solved;
    for (double joint : *state) {
      EXPECT_GE(joint, -M_PI / 2);
      EXPECT_LE(joint, M_PI / 2);
    }
  }
  EXPECT_GE(solved, 90);  // the views were made inside the limits: most are found there
  // Motion cost: the weighted joint distance.
  std::vector<double> moved(6, 0.0);
  moved[0] = 0.3, moved[1] = 0.4;
  EXPECT_NEAR(arm->MotionCost(std::vector<double>(6, 0.0), moved), 0.5, 1e-12);
  EXPECT_THAT(arm->ValidateState({1, 2}, "state").message(), HasSubstr("6 joint values"));
}

TEST(Arm, BadDescriptionsAreRefusedNamingTheField) {
  ArmConfig config = Ur5FromUrdf();
  config.urdf = "<robot name=\"broken\"><link name=";
  EXPECT_THAT(MakeArm(config).status().message(), HasSubstr("arm.urdf does not parse"));
  config = Ur5FromUrdf();
  config.tip_link = "camera";
  EXPECT_THAT(MakeArm(config).status().message(), HasSubstr("arm.tip_link 'camera'"));
  config = Ur5FromUrdf();
  config.tip_link = "base";
  EXPECT_THAT(MakeArm(config).status().message(), HasSubstr("no joints"));
  config = Ur5Dh();
  config.dh[2].min = 1, config.dh[2].max = 0;
  EXPECT_THAT(MakeArm(config).status().message(), HasSubstr("arm.dh[2].min must be <= max"));
  config = Ur5Dh();
  config.urdf = Ur5Urdf();
  EXPECT_THAT(MakeArm(config).status().message(), HasSubstr("either urdf"));
  config = Ur5Dh();
  config.joint_weights = {1, 2};
  EXPECT_THAT(MakeArm(config).status().message(), HasSubstr("one weight per joint (6)"));
}

// Answers label robot states with these names: a URDF's joints, DH rows' joint1..., the free
// flyer's body pose, a turntable's angle and rail.
TEST(Robots, StatesAreNamedByTheirVariables) {
  using ::testing::ElementsAre;
  EXPECT_THAT(MakeArm(Ur5FromUrdf()).value()->StateNames(),
              ElementsAre("j1", "j2", "j3", "j4", "j5", "j6"));
  EXPECT_THAT(MakeArm(Ur5Dh()).value()->StateNames(),
              ElementsAre("joint1", "joint2", "joint3", "joint4", "joint5", "joint6"));
  EXPECT_THAT(FreeFlyer().StateNames(), ElementsAre("x", "y", "z", "qw", "qx", "qy", "qz"));
  TurntableConfig turntable;
  turntable.rail_max = 0.3;
  const auto table = MakeTurntable(turntable).value();
  EXPECT_EQ(table->StateNames().size(), 2u);
  EXPECT_EQ(table->StateNames().size(), table->StateSpace().size());
}

TEST(Turntable, TurningTheTableMovesTheSensorTheOtherWay) {
  TurntableConfig config;
  config.sensor_pose = LookAt({1, 0, 0.2}, {0, 0, 0});
  config.rail_min = -0.1, config.rail_max = 0.3;
  const auto table = MakeTurntable(config).value();
  // The object turned by +90 degrees: the sensor sits at -90 degrees around it.
  const Pose turned = table->SensorPose({M_PI / 2, 0.1});
  EXPECT_TRUE(turned.translation().isApprox(Vec3(0, -1, 0.3), 1e-12));
  // Still looking parallel to where it looked at angle 0 from 0.2 m up, turned with the table.
  EXPECT_TRUE(turned.linear().col(2).isApprox(Vec3(0, 1, -0.2).normalized(), 1e-12));
  const RobotState state = table->StateForSensorPose(turned).value();
  EXPECT_NEAR(state[0], M_PI / 2, 1e-12);
  EXPECT_NEAR(state[1], 0.1, 1e-12);
  // A view off the sensor's circle, or above the rail, cannot be taken.
  EXPECT_FALSE(table->StateForSensorPose(LookAt({2, 0, 0.2}, {0, 0, 0})).has_value());
  EXPECT_FALSE(table->StateForSensorPose(LookAt({1, 0, 1.0}, {0, 0, 0.8})).has_value());
  // With end stops at [0, 2 pi] the same view is the turn of its angle between them.
  TurntableConfig stopped = config;
  stopped.continuous = false;
  stopped.min_angle = 0, stopped.max_angle = 2 * M_PI;
  const auto limited = MakeTurntable(stopped).value();
  EXPECT_NEAR(limited->StateForSensorPose(table->SensorPose({-M_PI / 2, 0}))->at(0), 1.5 * M_PI,
              1e-12);
  stopped.tolerance.axis_deg = 0;
  EXPECT_THAT(MakeTurntable(stopped).status().message(), HasSubstr("turntable.tolerance"));
  // Continuous: the short way round.
  EXPECT_NEAR(table->MotionCost({3.0, 0}, {-3.0, 0.2}), 2 * M_PI - 6.0 + 0.2, 1e-12);
  EXPECT_EQ(table->StateSpace().size(), 2u);
}

TEST(MobileBase, DrivesTurnsAndLiftsToAView) {
  MobileBaseConfig config;
  config.mast_min = 0, config.mast_max = 0.5;
  config.sensor_mount = FreeFlyerConfig::DefaultSensorMount();  // looking along the base's x
  config.sensor_mount.translation() = Vec3(0.1, 0, 1.0);
  const auto base = MakeMobileBase(config).value();
  const Pose pose = base->SensorPose({1, 2, M_PI / 2, 0.2});
  EXPECT_TRUE(pose.translation().isApprox(Vec3(1, 2.1, 1.2), 1e-12));
  EXPECT_TRUE(pose.linear().col(2).isApprox(Vec3(0, 1, 0), 1e-12));
  const RobotState state = base->StateForSensorPose(pose).value();
  EXPECT_NEAR(state[0], 1, 1e-12);
  EXPECT_NEAR(state[1], 2, 1e-12);
  EXPECT_NEAR(state[2], M_PI / 2, 1e-12);
  EXPECT_NEAR(state[3], 0.2, 1e-12);
  // A level sensor cannot look up, nor leave its limits.
  EXPECT_FALSE(base->StateForSensorPose(LookAt({0, 0, 1.2}, {1, 0, 2.2})).has_value());
  EXPECT_FALSE(base->StateForSensorPose(LookAt({9, 0, 1.2}, {10, 0, 1.2})).has_value());
  EXPECT_NEAR(base->MotionCost({0, 0, 0, 0}, {3, 4, M_PI, 0.1}), 5 + 0.5 * M_PI + 0.1, 1e-12);
}

TEST(Composed, ABaseCarryingAnArmReachesWhatNeitherReachesAlone) {
  ComposedConfig config;
  config.base.sensor_mount.translation() = Vec3(0, 0, 0.5);  // the arm on a 0.5 m column
  config.arm = Ur5FromUrdf();
  const auto robot = MakeComposed(config).value();
  // Looking down at a point on the floor 3 m away, from 0.6 m up.
  const Pose view = LookAt({3, 1, 0.6}, {3.2, 1, 0});
  const RobotState state = robot->StateForSensorPose(view).value();
  ASSERT_EQ(state.size(), 9u);
  EXPECT_TRUE(robot->IsFeasible(state));
  const Pose reached = robot->SensorPose(state);
  EXPECT_LT((reached.translation() - view.translation()).norm(), 1e-3);
  EXPECT_GT(reached.linear().col(2).dot(view.linear().col(2)), std::cos(0.5 * M_PI / 180));
  EXPECT_EQ(robot->StateSpace().size(), 9u);
}

}  // namespace
}  // namespace vantage
