// Known answers for an arm's links in a navigation map: a UR5 standing on a table top (z = 0), its
// links the capsules that stand for a URDF without collision shapes. A forearm through the table
// collides, a post in the way of the straight joint move is gone round (every state of the path
// checked again against the analytic post, not only against the map), unknown space is an
// obstacle under the strict policy only, and a plan flags the views whose every arm state puts a
// link in the table.
#include "vantage/arm_navigation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "scenes.h"
#include "ur5.h"
#include "vantage/planner.h"
#include "vantage/robots.h"

namespace vantage {
namespace {

using test::FillBox;
using test::MakeModel;

constexpr double kResolution = 0.04;
constexpr double kLinkRadius = 0.05;
// A post beside the arm, in the way of its swing from -x to -y, taller than the arm is high. Its
// faces lie on voxel faces, so the map's voxels are the post itself.
const Box kPost{Vec3(-0.56, -0.56, 0.0), Vec3(-0.36, -0.36, 0.6)};

double DistanceToBox(const Vec3& p, const Box& box) {
  return (p - p.cwiseMax(box.min).cwiseMin(box.max)).norm();
}

class ArmNavigation : public ::testing::Test {
 protected:
  ArmNavigation() {
    robot_ = MakeRobot(Ur5RobotConfig()).value();
    body_ = LinkBody::Make(robot_, kLinkRadius).value();
  }

  static RobotConfig Ur5RobotConfig() {
    RobotConfig config;
    config.kind = RobotKind::kArm;
    config.arm = test::Ur5FromUrdf();
    return config;
  }

  // The arm's reach box: free above the table top, the table below, unknown where `unknown` says.
  PartialModel Map(bool post, const std::optional<Box>& unknown = std::nullopt) const {
    const Box reach = *robot_->ReachBox();
    PartialModel map = MakeModel(kResolution, reach);
    FillBox(map, Box{reach.min, Vec3(reach.max.x(), reach.max.y(), 0.0)}, 0.9);
    FillBox(map, Box{Vec3(reach.min.x(), reach.min.y(), 0.0), reach.max}, 0.2);
    if (post) FillBox(map, kPost, 0.9);
    if (unknown) FillBox(map, *unknown, 0.5);
    return map;
  }

  NavigationQuery Query(UnknownSpace unknown = UnknownSpace::kObstacle) const {
    NavigationQuery query;
    query.unknown = unknown;
    return query;
  }

  // The upper arm raised 45 degrees and the forearm level, along -x at pan 0 (the wrist 0.3 m
  // above the table top); the pan turns it about the base's z.
  static RobotState Level(double pan = 0) { return {pan, -M_PI / 4, M_PI / 4, 0, 0, 0}; }

  // Points along each capsule's axis, 1 cm apart, at `state`: the links' cores.
  std::vector<Vec3> AxisPoints(const RobotState& state) const {
    const std::vector<Pose> frames = robot_->LinkFrames(state);
    std::vector<Vec3> points;
    for (std::size_t f = 1; f + 1 < frames.size(); ++f) {
      const Vec3 a = frames[f].translation(), b = frames[f + 1].translation();
      const int steps = std::max(1, int((b - a).norm() / 0.01));
      for (int s = 0; s <= steps; ++s) points.push_back(a + (b - a) * (double(s) / steps));
    }
    return points;
  }

  std::shared_ptr<const Robot> robot_;
  std::shared_ptr<const LinkBody> body_;
};

TEST_F(ArmNavigation, ABareUrdfGetsACapsulePerLinkAndAReachThatBoundsIt) {
  // Six non-zero offsets between the UR5's frames; no shape on the URDF.
  EXPECT_EQ(body_->shape_count(), 6u);
  double chain = 0;
  const std::vector<Pose> frames = robot_->LinkFrames(Level());
  for (std::size_t f = 1; f < frames.size(); ++f) {
    chain += (frames[f].translation() - frames[f - 1].translation()).norm();
  }
  EXPECT_NEAR(body_->reach(), chain + kLinkRadius, 1e-9);
  for (double pan : {0.0, 1.0, 2.5}) {
    for (const Vec3& p : AxisPoints({pan, -1.0, 1.2, 0.3, -0.5, 2.0})) {
      EXPECT_LE(p.norm(), body_->reach());
      EXPECT_TRUE(robot_->ReachBox()->Contains(p));
    }
  }
}

TEST_F(ArmNavigation, AForearmThroughTheTableCollidesAndTheLevelArmDoesNot) {
  const PartialModel map = Map(/*post=*/false);
  const NavigationGrid grid(map, Query());
  const LinkCollision links(grid, body_, Level());
  EXPECT_FALSE(links.CollidingLink(Level())) << *links.CollidingLink(Level());
  // The upper arm raised 30 degrees (the elbow 0.30 m up), the forearm straight down from it: the
  // wrist 0.09 m under the table top.
  const RobotState through{0, -M_PI / 6, 2 * M_PI / 3, 0, 0, 0};
  const std::vector<Pose> frames = robot_->LinkFrames(through);
  ASSERT_NEAR(frames[3].translation().z(), 0.089 + 0.425 * 0.5, 1e-3);          // the elbow
  ASSERT_NEAR(frames[4].translation().z(), 0.089 + 0.425 * 0.5 - 0.392, 1e-3);  // the wrist
  const std::optional<std::string> link = links.CollidingLink(through);
  ASSERT_TRUE(link);
  EXPECT_EQ(*link, "link3");  // the forearm: the capsule from the elbow's frame on
  const StatusOr<Path> path = PlanJointPath(links, Level(), through);
  ASSERT_FALSE(path.ok());
  EXPECT_EQ(path.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(path.status().message().find("the goal puts link link3"), std::string::npos)
      << path.status().message();
}

TEST_F(ArmNavigation, APostInTheWayOfTheSwingIsGoneRoundAndEveryStateClearsIt) {
  const PartialModel map = Map(/*post=*/true);
  const NavigationGrid grid(map, Query());
  const LinkCollision links(grid, body_, Level());
  const RobotState from = Level(0), to = Level(M_PI / 2);
  ASSERT_FALSE(links.CollidingLink(to));
  EXPECT_FALSE(links.SegmentIsClear(from, to));
  PathOptions options;
  options.time_limit_s = 5;
  const StatusOr<Path> path = PlanJointPath(links, from, to, options);
  ASSERT_TRUE(path.ok()) << path.status().message();
  EXPECT_EQ(path->planner, "rrt_connect");
  ASSERT_GE(path->states.size(), 3u);
  ASSERT_EQ(path->waypoints.size(), path->states.size());
  EXPECT_EQ(path->states.front(), from);
  EXPECT_EQ(path->states.back(), to);
  EXPECT_GT(path->length, robot_->MotionCost(from, to));
  EXPECT_GT(path->min_clearance, 0.0);
  EXPECT_EQ(path->unknown_voxels, 0u);
  for (std::size_t i = 0; i < path->states.size(); ++i) {
    EXPECT_TRUE(path->waypoints[i].isApprox(robot_->SensorPose(path->states[i])));
  }
  // The truth: every checked state keeps each link's core a link radius from the post (within
  // FCL's convex-solver tolerance, well below a millimetre).
  for (std::size_t i = 1; i < path->states.size(); ++i) {
    for (const RobotState& state : links.Samples(path->states[i - 1], path->states[i])) {
      for (const Vec3& p : AxisPoints(state)) {
        ASSERT_GE(DistanceToBox(p, kPost), kLinkRadius - 1e-4) << "at " << p.transpose();
      }
    }
  }
}

TEST_F(ArmNavigation, SamplesAreHalfAVoxelApartForEveryPointOfTheLinks) {
  const PartialModel map = Map(/*post=*/false);
  const NavigationGrid grid(map, Query());
  const LinkCollision links(grid, body_, Level());
  const std::vector<RobotState> samples = links.Samples(Level(0), Level(1.0));
  ASSERT_GE(samples.size(), 2u);
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const std::vector<Vec3> a = AxisPoints(samples[i - 1]), b = AxisPoints(samples[i]);
    for (std::size_t p = 0; p < a.size(); ++p) {
      EXPECT_LE((a[p] - b[p]).norm(), 0.5 * kResolution + 1e-9);
    }
  }
}

TEST_F(ArmNavigation, UnknownSpaceBlocksTheStrictPolicyAndIsCountedByTheOptimisticOne) {
  // Nobody has seen the space the swing passes through, beyond the clearing sphere.
  const Box unseen{Vec3(-0.7, -0.8, 0.0), Vec3(-0.2, -0.3, 0.45)};
  const PartialModel map = Map(/*post=*/false, unseen);
  const RobotState from = Level(0), to = Level(M_PI / 2);
  NavigationQuery strict = Query(UnknownSpace::kObstacle);
  strict.clearing_radius = 0.1;
  strict.clearing_centre = robot_->SensorPose(from).translation();
  const NavigationGrid strict_grid(map, strict);
  const LinkCollision strict_links(strict_grid, body_, from);
  EXPECT_FALSE(strict_links.SegmentIsClear(from, to));
  const NavigationGrid optimistic_grid(map, Query(UnknownSpace::kFree));
  const LinkCollision optimistic_links(optimistic_grid, body_, from);
  const StatusOr<Path> path = PlanJointPath(optimistic_links, from, to);
  ASSERT_TRUE(path.ok()) << path.status().message();
  EXPECT_EQ(path->planner, "straight");
  EXPECT_GT(path->unknown_voxels, 0u);
}

TEST_F(ArmNavigation, APlanFlagsTheViewsWhoseEveryArmStateCrossesTheTable) {
  // The object: a small box on the table in front of the arm; views around it on a sphere, the
  // lower half of which lies under the table top.
  const Box workspace{Vec3(0.3, -0.1, 0.0), Vec3(0.5, 0.1, 0.2)};
  PartialModel model = MakeModel(0.02, workspace);
  FillBox(model, Box{Vec3(0.35, -0.05, 0.0), Vec3(0.45, 0.05, 0.1)}, 0.9);
  model.set_scans_integrated(1);
  const PartialModel map = Map(/*post=*/false);
  SensorConfig sensor_config;
  sensor_config.width = 32;
  sensor_config.height = 24;
  const Sensor sensor(sensor_config);
  ThreadPool pool(2);
  Planner planner(pool);
  PlanRequest request;
  request.synthesis_params = {{"count", "48"}, {"radius", "0.35"}};
  request.top_k = 10;
  request.paths = 2;
  request.current_state = RobotState{0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0};
  request.navigation_map = &map;
  request.navigation.link_radius = kLinkRadius;
  request.navigation.path_time_limit_s = 5;
  request.link_body = body_;
  const StatusOr<PlanResult> plan = planner.Plan(model, sensor, *robot_, request);
  ASSERT_TRUE(plan.ok()) << plan.status().message();
  ASSERT_FALSE(plan->views.empty());
  ASSERT_FALSE(plan->unreachable.empty());
  const NavigationGrid grid(map, Query());
  const LinkCollision links(grid, body_, request.current_state);
  for (const ScoredView& view : plan->unreachable) {
    EXPECT_EQ(view.reachability, Reachability::kInCollision);
  }
  // Views under the table top are among them: no arm state puts a camera there.
  bool below = false;
  for (const ScoredView& view : plan->unreachable) {
    below = below || view.view.sensor_pose.translation().z() < -kResolution;
  }
  EXPECT_TRUE(below);
  for (const ScoredView& view : plan->views) {
    EXPECT_EQ(view.reachability, Reachability::kReachable);
    EXPECT_FALSE(links.CollidingLink(view.view.state));
    EXPECT_GE(view.view.sensor_pose.translation().z(), 0.0);
  }
  for (std::size_t i = 0; i < 2 && i < plan->views.size(); ++i) {
    const ScoredView& view = plan->views[i];
    ASSERT_TRUE(view.path) << view.path_error;
    EXPECT_EQ(view.path->states.back(), view.view.state);
    for (std::size_t s = 1; s < view.path->states.size(); ++s) {
      EXPECT_TRUE(links.SegmentIsClear(view.path->states[s - 1], view.path->states[s]));
    }
  }
}

TEST_F(ArmNavigation, AnArmPlanInANavigationMapNeedsItsCurrentState) {
  PartialModel model = MakeModel(0.02, Box{Vec3(0.3, -0.1, 0.0), Vec3(0.5, 0.1, 0.2)});
  FillBox(model, Box{Vec3(0.35, -0.05, 0.0), Vec3(0.45, 0.05, 0.1)}, 0.9);
  model.set_scans_integrated(1);
  const PartialModel map = Map(/*post=*/false);
  ThreadPool pool(1);
  Planner planner(pool);
  PlanRequest request;
  request.navigation_map = &map;
  request.link_body = body_;
  const StatusOr<PlanResult> plan = planner.Plan(model, Sensor(SensorConfig{}), *robot_, request);
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().code(), StatusCode::kInvalidArgument) << plan.status().message();
  EXPECT_NE(plan.status().message().find("current_robot_state"), std::string::npos);
}

TEST(LinkBody, UrdfShapesAreReadAndABadMeshIsNamed) {
  const std::string shapes = R"(<robot name="r">
    <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
    <link name="arm"><collision><origin xyz="0 0 0.25"/>
      <geometry><cylinder radius="0.04" length="0.5"/></geometry></collision></link>
    <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
    <link name="camera"><collision><geometry><box size="0.05 0.1 0.03"/></geometry></collision>
    </link>
    <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
      <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    <joint name="j2" type="revolute"><parent link="arm"/><child link="tip"/>
      <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
      <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
    <joint name="cam" type="fixed"><parent link="tip"/><child link="camera"/>
      <origin xyz="0.05 0 0"/></joint>
  </robot>)";
  RobotConfig config;
  config.kind = RobotKind::kArm;
  config.arm.urdf = shapes;
  config.arm.base_link = "base";
  config.arm.tip_link = "tip";
  const std::shared_ptr<const Robot> robot = MakeRobot(config).value();
  const std::shared_ptr<const LinkBody> body = LinkBody::Make(robot, kLinkRadius).value();
  // Base box, arm cylinder, tip sphere, the camera fixed below the tip: no capsule is needed.
  ASSERT_EQ(robot->Links()->shapes.size(), 4u);
  EXPECT_EQ(body->shape_count(), 4u);
  EXPECT_EQ(robot->Links()->shapes[3].type, LinkShape::Type::kBox);
  EXPECT_TRUE(robot->Links()->shapes[3].origin.translation().isApprox(Vec3(0.05, 0, 0)));

  std::string meshed = shapes;
  meshed.replace(meshed.find("<sphere radius=\"0.05\"/>"), 23,
                 "<mesh filename=\"package://nowhere/tip.stl\"/>");
  config.arm.urdf = meshed;
  const std::shared_ptr<const Robot> with_mesh = MakeRobot(config).value();
  const StatusOr<std::shared_ptr<const LinkBody>> bad = LinkBody::Make(with_mesh, kLinkRadius);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("link 'tip'"), std::string::npos) << bad.status().message();
}

}  // namespace
}  // namespace vantage
