#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "vantage/robot.h"
#include "vantage/sensor.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;

TEST(Sensor, RaysGoThroughPixelCentresOfThePinholeImagePlane) {
  const Sensor sensor(SensorConfig{4, 3, 90, 60, 0.1, 3.0});
  ASSERT_EQ(sensor.rays().size(), 12u);
  EXPECT_NEAR(sensor.focal_x(), 2.0 / std::tan(M_PI / 4), 1e-12);
  EXPECT_NEAR(sensor.focal_y(), 1.5 / std::tan(M_PI / 6), 1e-12);
  for (const Vec3& ray : sensor.rays()) EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
  // Row-major: u grows to the right (+x), v grows down (+y).
  const Vec3 first = sensor.rays()[0];
  EXPECT_NEAR(first.x() / first.z(), -1.5 / sensor.focal_x(), 1e-12);
  EXPECT_NEAR(first.y() / first.z(), -1.0 / sensor.focal_y(), 1e-12);
  const Vec3 last = sensor.rays()[11];
  EXPECT_NEAR(last.x() / last.z(), 1.5 / sensor.focal_x(), 1e-12);
  EXPECT_NEAR(last.y() / last.z(), 1.0 / sensor.focal_y(), 1e-12);
  // The middle row (v = 1) lies in the x-z plane.
  EXPECT_NEAR(sensor.rays()[4].y(), 0.0, 1e-12);
}

TEST(Sensor, OddSizesHaveACentreRayOnTheDirectorRay) {
  const Sensor sensor(SensorConfig{3, 3, 58, 45, 0.1, 3.0});
  EXPECT_TRUE(sensor.rays()[4].isApprox(Sensor::DirectorRay()));
  // The outermost pixel centres sit 2/3 of the way to the image edge, at tan(fov/2).
  EXPECT_NEAR(sensor.rays()[5].x() / sensor.rays()[5].z(), std::tan(29 * M_PI / 180) * 2 / 3,
              1e-12);
}

TEST(Sensor, EachBadFieldIsNamed) {
  const auto expect_rejected = [](SensorConfig config, const std::string& field) {
    const Status status = ValidateSensorConfig(config);
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument) << field;
    EXPECT_THAT(status.message(), HasSubstr(field));
    EXPECT_THROW(Sensor{config}, std::invalid_argument);
  };
  SensorConfig config;
  config.width = 0;
  expect_rejected(config, "sensor.width");
  config = {};
  config.height = 5000;
  expect_rejected(config, "sensor.height");
  config = {};
  config.horizontal_fov_deg = 0;
  expect_rejected(config, "sensor.horizontal_fov_deg");
  config = {};
  config.vertical_fov_deg = 180;
  expect_rejected(config, "sensor.vertical_fov_deg");
  config = {};
  config.min_depth = -1;
  expect_rejected(config, "sensor.min_depth");
  config = {};
  config.max_depth = 0.05;
  expect_rejected(config, "sensor.max_depth");
}

TEST(LookAt, OpticalAxisPointsAtTheTargetWithImageUpTowardWorldUp) {
  const Vec3 eye(1, 2, 0.5);
  const Vec3 target(-1, 0, 0);
  const Pose pose = LookAt(eye, target);
  EXPECT_TRUE(pose.translation().isApprox(eye));
  EXPECT_TRUE(pose.linear().col(2).isApprox((target - eye).normalized()));
  EXPECT_NEAR(pose.linear().col(0).z(), 0.0, 1e-12);  // image rows stay horizontal
  EXPECT_LT(pose.linear().col(1).z(), 0.0);           // image y points down
  EXPECT_NEAR(pose.linear().determinant(), 1.0, 1e-12);
  // Straight down still gives a rotation.
  const Pose down = LookAt(Vec3(0, 0, 2), Vec3::Zero());
  EXPECT_TRUE(down.linear().col(2).isApprox(Vec3(0, 0, -1)));
  EXPECT_NEAR(down.linear().determinant(), 1.0, 1e-12);
}

TEST(FreeFlyer, DefaultMountLooksAlongTheBodyXAxis) {
  const FreeFlyer robot;
  const RobotState identity = {0, 0, 0, 1, 0, 0, 0};
  const Pose sensor = robot.SensorPose(identity);
  EXPECT_TRUE(sensor.linear().col(2).isApprox(Vec3::UnitX()));   // optical axis forward
  EXPECT_TRUE(sensor.linear().col(0).isApprox(-Vec3::UnitY()));  // image right = body right
  EXPECT_TRUE(sensor.linear().col(1).isApprox(-Vec3::UnitZ()));  // image down = body down
}

TEST(FreeFlyer, StateForSensorPoseInvertsSensorPose) {
  const FreeFlyer robot;
  const Pose wanted = LookAt(Vec3(0.3, -1.2, 0.8), Vec3(0, 0, 0.1));
  const RobotState state = robot.StateForSensorPose(wanted).value();
  ASSERT_EQ(state.size(), 7u);
  EXPECT_TRUE(robot.ValidateState(state, "state").ok());
  EXPECT_TRUE(robot.SensorPose(state).isApprox(wanted, 1e-9));
  // The body sits where the sensor is (the default mount has no offset) and is level: its
  // forward axis is the optical axis, its z axis has no roll.
  const Pose body = FreeFlyer::BodyPose(state);
  EXPECT_TRUE(body.linear().col(0).isApprox(wanted.linear().col(2)));
  EXPECT_NEAR(body.linear().col(1).z(), 0.0, 1e-9);
}

TEST(FreeFlyer, FeasibleOnlyInsideThePositionLimits) {
  FreeFlyerConfig config;
  config.position_limits = Box{Vec3(-1, -1, 0), Vec3(1, 1, 2)};
  const FreeFlyer robot(config);
  EXPECT_TRUE(robot.IsFeasible({0, 0, 1, 1, 0, 0, 0}));
  EXPECT_TRUE(robot.IsFeasible({1, 1, 2, 0, 0, 0, 1}));
  EXPECT_FALSE(robot.IsFeasible({0, 0, -0.1, 1, 0, 0, 0}));
  EXPECT_FALSE(robot.IsFeasible({1.5, 0, 1, 1, 0, 0, 0}));
  EXPECT_FALSE(robot.IsFeasible({0, 0, 1, 1, 0, 0}));     // too short
  EXPECT_FALSE(robot.IsFeasible({0, 0, 1, 2, 0, 0, 0}));  // not a unit quaternion
}

TEST(FreeFlyer, BadStatesAreNamed) {
  const FreeFlyer robot;
  EXPECT_THAT(robot.ValidateState({0, 0, 0}, "current_state").message(),
              HasSubstr("current_state must have 7 values"));
  EXPECT_THAT(robot.ValidateState({0, 0, 0, 0, 0, 0, 0}, "current_state").message(),
              HasSubstr("unit quaternion"));
  EXPECT_THAT(robot.ValidateState({0, std::nan(""), 0, 1, 0, 0, 0}, "s").message(),
              HasSubstr("finite"));
}

TEST(FreeFlyer, MotionCostAddsTranslationAndWeightedRotation) {
  FreeFlyerConfig config;
  config.rotation_weight = 0.5;
  const FreeFlyer robot(config);
  const double s = std::sqrt(0.5);
  // 1 m along x and a quarter turn about z.
  EXPECT_NEAR(robot.MotionCost({0, 0, 0, 1, 0, 0, 0}, {1, 0, 0, s, 0, 0, s}), 1.0 + 0.5 * M_PI / 2,
              1e-9);
  EXPECT_NEAR(robot.MotionCost({0, 0, 0, 1, 0, 0, 0}, {0, 0, 0, 1, 0, 0, 0}), 0.0, 1e-12);
}

TEST(FreeFlyer, BadConfigIsNamed) {
  FreeFlyerConfig config;
  config.position_limits.min.x() = 10;
  EXPECT_THAT(ValidateFreeFlyerConfig(config).message(), HasSubstr("robot.position_limits"));
  config = {};
  config.sensor_mount.linear() *= 2.0;
  EXPECT_THAT(ValidateFreeFlyerConfig(config).message(), HasSubstr("robot.sensor_mount"));
  EXPECT_TRUE(ValidateFreeFlyerConfig({}).ok());
}

}  // namespace
}  // namespace vantage
