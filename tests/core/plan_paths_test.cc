// Plans in a session with a navigation map: a sphere scanned once, the free flyer beside it with a
// body radius. Unreachable candidates are reported with their reason, motion costs are the lengths
// of flyable paths, and every returned path keeps the body clear of the true sphere.
#include <gtest/gtest.h>

#include <cmath>

#include "scenes.h"
#include "vantage/session.h"

namespace vantage {
namespace {

constexpr double kSphere = 0.15;
constexpr double kBody = 0.15;

class PlanPaths : public ::testing::Test {
 protected:
  PlanPaths() : pool_(2), planner_(pool_) {
    config_.model.resolution = 0.02;
    config_.model.workspace = Box{Vec3::Constant(-0.3), Vec3::Constant(0.3)};
    config_.sensor.width = 64;
    config_.sensor.height = 48;
    config_.robot.position_limits = Box{Vec3::Constant(-1.5), Vec3::Constant(1.5)};
    config_.navigation.enabled = true;
    config_.navigation.resolution = 0.05;
    config_.navigation.body_radius = kBody;
    config_.navigation.clearing_radius = 0.7;
  }

  PlanningSession ScannedSession() {
    PlanningSession session = PlanningSession::Create(config_).value();
    const Sensor sensor(config_.sensor);
    for (const Vec3& eye : {Vec3(1, 0, 0), Vec3(-0.2, 1, 0.3)}) {
      const test::WorldScan world = test::ScanSphere(sensor, LookAt(eye, Vec3::Zero()),
                                                     Vec3::Zero(), kSphere, /*clear_misses=*/true);
      Scan scan;
      scan.frame = ScanFrame::kWorld;
      scan.sensor_pose = LookAt(eye, Vec3::Zero());
      scan.points = world.points;
      EXPECT_TRUE(session.Integrate(scan).ok());
    }
    return session;
  }

  PlanRequest Request(const PlanningSession& session) const {
    PlanRequest request;
    request.synthesis_params = {{"count", "64"}, {"radius", "0.8"}};
    request.top_k = 5;
    request.paths = 3;
    const Pose body =
        LookAt(Vec3(1, 0, 0), Vec3::Zero()) * session.config().robot.sensor_mount.inverse();
    request.current_state = FreeFlyer::StateOfBodyPose(body);
    return request;
  }

  ThreadPool pool_;
  Planner planner_;
  SessionConfig config_;
};

TEST_F(PlanPaths, UnreachableViewsAreReportedAndPathsAvoidTheSphere) {
  const PlanningSession session = ScannedSession();
  ASSERT_NE(session.navigation_map(), nullptr);
  EXPECT_EQ(session.navigation_map()->scans_integrated(), 2u);
  const PlanRequest request = Request(session);
  const StatusOr<PlannedViews> planned = session.Plan(planner_, request, StopCriteria{});
  ASSERT_TRUE(planned.ok()) << planned.status().message();
  const PlanResult& plan = planned->plan;
  // Two scans cannot have cleared the whole view sphere: the rest is unknown, strictly an obstacle.
  ASSERT_FALSE(plan.unreachable.empty());
  ASSERT_FALSE(plan.views.empty());
  EXPECT_EQ(plan.views.size(), std::min<std::size_t>(5, plan.feasible - plan.unreachable.size()));
  EXPECT_EQ(plan.navigation_revision, 2u);
  for (const ScoredView& view : plan.unreachable)
    EXPECT_NE(view.reachability, Reachability::kReachable);
  const Vec3 start = FreeFlyer::BodyPose(*request.current_state).translation();
  NavigationQuery query;
  query.body_radius = kBody;
  query.clearing_centre = start;
  query.clearing_radius = 0.7;
  const NavigationGrid grid(*session.navigation_map(), query);
  int paths = 0;
  for (std::size_t i = 0; i < plan.views.size(); ++i) {
    const ScoredView& view = plan.views[i];
    EXPECT_EQ(view.reachability, Reachability::kReachable);
    const Vec3 goal = FreeFlyer::BodyPose(view.view.state).translation();
    EXPECT_GE(view.motion_cost, (goal - start).norm() - 1e-9);
    if (i >= 3) {
      EXPECT_FALSE(view.path.has_value());
      continue;
    }
    ASSERT_TRUE(view.path.has_value()) << view.path_error;
    ++paths;
    const Path& path = *view.path;
    EXPECT_TRUE(path.waypoints.front().translation().isApprox(start));
    EXPECT_TRUE(path.waypoints.back().isApprox(FreeFlyer::BodyPose(view.view.state)));
    EXPECT_EQ(path.map_revision, 2u);
    EXPECT_GE(path.min_clearance, kBody);
    EXPECT_LE(path.length, view.motion_cost + 1e-6 + 0.2 * path.length);
    for (std::size_t w = 1; w < path.waypoints.size(); ++w) {
      const Vec3 a = path.waypoints[w - 1].translation(), b = path.waypoints[w].translation();
      EXPECT_TRUE(grid.SegmentIsFree(a, b));
      for (int s = 0; s <= 100; ++s) {
        const Vec3 p = a + (b - a) * (s / 100.0);
        ASSERT_GE(p.norm(), kSphere + kBody) << "the body touches the sphere at " << p.transpose();
      }
    }
  }
  EXPECT_EQ(paths, 3);
}

TEST_F(PlanPaths, VisitingPathsLeadFromTheRobotThroughTheViewsInOrder) {
  const PlanningSession session = ScannedSession();
  PlanRequest request = Request(session);
  request.paths = 0;
  request.visiting_paths = true;
  request.unknown_space = UnknownSpace::kFree;  // more of the sphere's views are reachable
  const StatusOr<PlannedViews> planned = session.Plan(planner_, request, StopCriteria{});
  ASSERT_TRUE(planned.ok()) << planned.status().message();
  const PlanResult& plan = planned->plan;
  ASSERT_EQ(plan.visiting_order.size(), plan.views.size());
  ASSERT_EQ(plan.visiting_paths.size(), plan.visiting_order.size()) << plan.visiting_paths_error;
  EXPECT_TRUE(plan.visiting_paths_error.empty());
  Vec3 at = FreeFlyer::BodyPose(*request.current_state).translation();
  for (std::size_t leg = 0; leg < plan.visiting_paths.size(); ++leg) {
    const Path& path = plan.visiting_paths[leg];
    const Pose goal = FreeFlyer::BodyPose(plan.views[plan.visiting_order[leg]].view.state);
    EXPECT_TRUE(path.waypoints.front().translation().isApprox(at)) << "leg " << leg;
    EXPECT_TRUE(path.waypoints.back().isApprox(goal)) << "leg " << leg;
    for (std::size_t w = 1; w < path.waypoints.size(); ++w) {
      const Vec3 a = path.waypoints[w - 1].translation(), b = path.waypoints[w].translation();
      for (int s = 0; s <= 100; ++s) {
        ASSERT_GE((a + (b - a) * (s / 100.0)).norm(), kSphere + kBody) << "leg " << leg;
      }
    }
    at = goal.translation();
  }
  request.current_state.reset();
  EXPECT_NE(
      session.Plan(planner_, request, StopCriteria{}).status().message().find("visiting_paths"),
      std::string::npos);
}

TEST_F(PlanPaths, TheOptimisticPolicyReachesMoreAndUnreachableViewsCanBeRanked) {
  const PlanningSession session = ScannedSession();
  PlanRequest request = Request(session);
  const StatusOr<PlannedViews> strict = session.Plan(planner_, request, StopCriteria{});
  ASSERT_TRUE(strict.ok());
  request.unknown_space = UnknownSpace::kFree;
  const StatusOr<PlannedViews> optimistic = session.Plan(planner_, request, StopCriteria{});
  ASSERT_TRUE(optimistic.ok()) << optimistic.status().message();
  EXPECT_LT(optimistic->plan.unreachable.size(), strict->plan.unreachable.size());
  request.unknown_space.reset();
  request.include_unreachable = true;
  request.top_k = 64;
  request.paths = 0;
  const StatusOr<PlannedViews> all = session.Plan(planner_, request, StopCriteria{});
  ASSERT_TRUE(all.ok());
  EXPECT_TRUE(all->plan.unreachable.empty());
  EXPECT_EQ(all->plan.views.size(), all->plan.feasible);
  std::size_t flagged = 0;
  for (const ScoredView& view : all->plan.views) {
    flagged += view.reachability != Reachability::kReachable;
  }
  EXPECT_EQ(flagged, strict->plan.unreachable.size());
}

TEST_F(PlanPaths, ARobotInCollisionAndBadRequestsAreRefused) {
  const PlanningSession session = ScannedSession();
  PlanRequest request = Request(session);
  // The body's centre 0.2 m from the sphere's centre: inside it, nearly.
  request.current_state =
      FreeFlyer::StateOfBodyPose(MakePose(Vec3(0.2, 0, 0), Eigen::Quaterniond::Identity()));
  const StatusOr<PlannedViews> collided = session.Plan(planner_, request, StopCriteria{});
  EXPECT_EQ(collided.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(collided.status().message().find("current_robot_pose"), std::string::npos);
  request = Request(session);
  request.current_state.reset();
  EXPECT_NE(session.Plan(planner_, request, StopCriteria{}).status().message().find("paths > 0"),
            std::string::npos);
  // Without a navigation map, the path fields are refused by name.
  SessionConfig plain = config_;
  plain.navigation.enabled = false;
  const PlanningSession without = PlanningSession::Create(plain).value();
  EXPECT_NE(planner_.Plan(without.model(), without.sensor(), without.robot(), Request(without))
                .status()
                .message()
                .find("navigation.enabled"),
            std::string::npos);
}

TEST_F(PlanPaths, NavigationIsForRobotsThatFlyAndArms) {
  SessionConfig config = config_;
  config.robot.kind = RobotKind::kTurntable;
  const Status status = ValidateSessionConfig(config);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("navigation is for robots that fly (free_flyer, drone) and arms"),
            std::string::npos);
}

}  // namespace
}  // namespace vantage

namespace vantage {
namespace {

RobotConfig DroneRobotConfig() {
  RobotConfig config;
  config.kind = RobotKind::kDrone;
  config.position_limits = Box{Vec3::Constant(-1.5), Vec3::Constant(1.5)};
  config.drone.floor_z = -0.2;
  return config;
}

TEST(Drone, ViewsKeepTheBodyLevelAndTheGimbalWithinItsLimits) {
  const std::shared_ptr<const Robot> drone = MakeRobot(DroneRobotConfig()).value();
  // Looking down at the origin from above and aside: yaw toward it, pitch down 45 degrees.
  const Pose view = LookAt(Vec3(0.5, 0, 0.5), Vec3::Zero());
  const RobotState state = drone->StateForSensorPose(view).value();
  ASSERT_EQ(state.size(), 5u);
  EXPECT_NEAR(state[3], M_PI, 1e-9);
  EXPECT_NEAR(state[4], -M_PI / 4, 1e-9);
  const Pose reached = drone->ReachedSensorPose(state, view);
  EXPECT_TRUE(reached.translation().isApprox(view.translation()));
  EXPECT_NEAR(reached.linear().col(2).dot(view.linear().col(2)), 1.0, 1e-9);  // the same axis
  EXPECT_NEAR(reached.linear().col(0).z(), 0.0, 1e-12);  // a level horizon in the image
  const Pose body = drone->FlyingBodyPose(state).value();
  EXPECT_NEAR(body.linear().col(2).dot(Vec3::UnitZ()), 1.0, 1e-12);  // the body is level
  // Looking up past the gimbal's 30 degrees, below the floor, outside the geofence: infeasible.
  EXPECT_FALSE(drone->StateForSensorPose(LookAt(Vec3(0.5, 0, 0), Vec3(0, 0, 0.5))).has_value());
  EXPECT_FALSE(drone->StateForSensorPose(LookAt(Vec3(0.5, 0, -0.3), Vec3::Zero())).has_value());
  EXPECT_FALSE(drone->StateForSensorPose(LookAt(Vec3(2, 0, 0), Vec3::Zero())).has_value());
  // Straight down: the image's right axis gives the heading.
  const RobotState down = drone->StateForSensorPose(LookAt(Vec3(0, 0, 1), Vec3::Zero())).value();
  EXPECT_NEAR(down[4], -M_PI / 2, 1e-9);
  EXPECT_NEAR(drone->SensorPose(down).linear().col(2).z(), -1.0, 1e-9);
  EXPECT_NE(drone->ValidateState({0, 0, 0}, "state").message().find("5 values"), std::string::npos);
}

TEST(Drone, APlanPutsEveryViewAboveTheFloorWithALevelBodyAndAPath) {
  SessionConfig config;
  config.model.resolution = 0.02;
  config.model.workspace = Box{Vec3::Constant(-0.3), Vec3::Constant(0.3)};
  config.sensor.width = 64;
  config.sensor.height = 48;
  config.robot = DroneRobotConfig();
  EXPECT_NE(ValidateSessionConfig(config).message().find("a drone needs navigation.enabled"),
            std::string::npos);
  config.navigation.enabled = true;
  config.navigation.resolution = 0.05;
  config.navigation.body_radius = 0.15;
  PlanningSession session = PlanningSession::Create(config).value();
  const Sensor sensor(config.sensor);
  const Pose first = LookAt(Vec3(1, 0, 0.3), Vec3::Zero());
  const test::WorldScan world =
      test::ScanSphere(sensor, first, Vec3::Zero(), kSphere, /*clear_misses=*/true);
  Scan scan;
  scan.frame = ScanFrame::kWorld;
  scan.sensor_pose = first;
  scan.points = world.points;
  ASSERT_TRUE(session.Integrate(scan).ok());
  ThreadPool pool(2);
  const Planner planner(pool);
  PlanRequest request;
  request.synthesis_params = {{"count", "64"}, {"radius", "0.8"}};
  request.top_k = 8;
  request.paths = 2;
  request.unknown_space = UnknownSpace::kFree;
  request.current_state = session.robot().StateForSensorPose(first).value();
  const StatusOr<PlannedViews> planned = session.Plan(planner, request, StopCriteria{});
  ASSERT_TRUE(planned.ok()) << planned.status().message();
  ASSERT_FALSE(planned->plan.views.empty());
  // The view sphere reaches 0.8 m below the object; the floor at -0.2 m and the body keep the
  // drone above -0.2 + 0.15.
  for (const ScoredView& view : planned->plan.views) {
    EXPECT_GE(view.view.sensor_pose.translation().z(), -0.2 + 0.15 - 1e-9);
    const Pose body = session.robot().FlyingBodyPose(view.view.state).value();
    EXPECT_NEAR(body.linear().col(2).z(), 1.0, 1e-12);
    EXPECT_LE(view.view.state[4], M_PI / 6 + 1e-9);
  }
  for (int i = 0; i < 2; ++i) {
    const ScoredView& view = planned->plan.views[i];
    ASSERT_TRUE(view.path.has_value()) << view.path_error;
    for (const Pose& waypoint : view.path->waypoints) {
      EXPECT_GE(waypoint.translation().z(), -0.2 + 0.15 - 1e-9);
    }
  }
}

}  // namespace
}  // namespace vantage
