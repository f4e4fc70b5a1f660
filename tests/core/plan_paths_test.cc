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

TEST_F(PlanPaths, NavigationIsForRobotsThatFly) {
  SessionConfig config = config_;
  config.robot.kind = RobotKind::kTurntable;
  const Status status = ValidateSessionConfig(config);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("navigation is for robots that fly"), std::string::npos);
}

}  // namespace
}  // namespace vantage
