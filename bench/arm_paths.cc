// An arm's safe motion: a UR5 beside the scanned bunny. A plan's costing (every candidate's links
// checked, another IK solution taken where they collide) against its evaluation, and joint-space
// paths to clear states drawn at random.
#include "arm_paths.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "scenes.h"
#include "vantage/arm_navigation.h"
#include "vantage/robots.h"
#include "vantage/sim/objects.h"

namespace vantage::bench {
namespace {

// The UR5 (Universal Robots' standard DH table), its base 0.6 m from the bunny's centre.
SessionConfig ArmConfig() {
  SessionConfig config = MakeConfig(0.01, 0.6, 160, 120);
  constexpr double d[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  constexpr double a[6] = {0, -0.425, -0.39225, 0, 0, 0};
  constexpr double alpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  config.robot.kind = RobotKind::kArm;
  for (int i = 0; i < 6; ++i) {
    DhJoint row;
    row.a = a[i], row.alpha = alpha[i], row.d = d[i];
    row.min = -2 * M_PI, row.max = 2 * M_PI;
    config.robot.arm.dh.push_back(row);
  }
  config.robot.arm.base_pose = MakePose(Vec3(-0.6, 0, -0.2), Eigen::Quaterniond::Identity());
  config.navigation.enabled = true;
  config.navigation.resolution = 0.04;
  config.navigation.link_radius = 0.04;
  config.navigation.unknown = UnknownSpace::kFree;  // an arm's cell, as MoveIt's octomap takes it
  config.navigation.path_time_limit_s = 1.0;
  return config;
}

// The arm raised above its base, the camera turned to the bunny.
const RobotState kStart{0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0};

struct ArmFigures {
  int tried = 0, found = 0, straight = 0, not_clear = 0;
  std::vector<double> ms, over_straight;
  double least_clearance = 1e9;
};

}  // namespace

int RunArmPaths(bool quick, const sim::RangeSimulator& simulator) {
  const SessionConfig config = ArmConfig();
  PlanningSession session = PlanningSession::Create(config).value();
  for (int i = 0; i < (quick ? 3 : 6); ++i) {
    const double angle = 2.0 * M_PI * i / (quick ? 3 : 6);
    (void)session.Integrate(
        BunnyScan(simulator, config,
                  LookAt(0.8 * Vec3(std::cos(angle), std::sin(angle), 0.3), Vec3::Zero())));
  }
  std::printf(
      "arm paths: a UR5 0.6 m from the bunny, navigation map %.2f m voxels over its reach, links "
      "capsules of %.2f m, unknown space free\n",
      config.navigation.resolution, config.navigation.link_radius);
  ThreadPool pool(2);
  const Planner planner(pool);
  PlanRequest request;
  request.metric = "fig";  // as the baseline was measured
  request.synthesis_params = {{"count", quick ? "64" : "320"}, {"radius", "0.5"}};
  request.top_k = 10;
  request.current_state = kStart;
  StatusOr<PlannedViews> plan = session.Plan(planner, request, StopCriteria{});
  if (!plan.ok()) {
    std::fprintf(stderr, "vantage-bench: %s\n", plan.status().message().c_str());
    return 1;
  }
  std::printf(
      "  plan of %s candidates (%u reachable by IK, %zu with every IK state in collision): "
      "costing every candidate %.1f ms, evaluation %.1f ms, plan %.1f ms\n",
      request.synthesis_params["count"].c_str(), plan->plan.feasible, plan->plan.unreachable.size(),
      plan->plan.timings.navigation_ms, plan->plan.timings.evaluation_ms,
      plan->plan.timings.total_ms);

  const std::shared_ptr<const Robot> robot = MakeRobot(config.robot).value();
  const std::shared_ptr<const LinkBody> body =
      LinkBody::Make(robot, config.navigation.link_radius).value();
  const NavigationGrid grid(*session.navigation_map(),
                            MakeNavigationQuery(config.navigation, std::nullopt, std::nullopt));
  const LinkCollision links(grid, body, kStart);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  ArmFigures figures;
  PathOptions options;
  options.time_limit_s = config.navigation.path_time_limit_s;
  while (figures.tried < (quick ? 10 : 100)) {
    RobotState goal(6);
    for (double& value : goal) value = angle(random);
    if (links.CollidingLink(goal)) continue;
    ++figures.tried;
    const Clock::time_point began = Clock::now();
    StatusOr<Path> path = PlanJointPath(links, kStart, goal, options);
    const double ms = MillisecondsSince(began);
    if (!path.ok()) continue;
    ++figures.found;
    figures.straight += path->planner == "straight";
    figures.ms.push_back(ms);
    figures.over_straight.push_back(path->length / robot->MotionCost(kStart, goal));
    figures.least_clearance = std::min(figures.least_clearance, path->min_clearance);
    for (std::size_t i = 1; i < path->states.size(); ++i) {
      figures.not_clear += !links.SegmentIsClear(path->states[i - 1], path->states[i]);
    }
  }
  std::printf(
      "  joint paths to clear random states: success %d/%d (%d straight)  time median %.2f ms  "
      "p95 %.2f ms  length/straight joint distance median %.3f p95 %.3f  least clearance %.3f m  "
      "segments not clear on re-check %d\n",
      figures.found, figures.tried, figures.straight, Percentile(figures.ms, 0.5),
      Percentile(figures.ms, 0.95), Percentile(figures.over_straight, 0.5),
      Percentile(figures.over_straight, 0.95), figures.least_clearance, figures.not_clear);
  return figures.not_clear == 0 ? 0 : 1;
}

}  // namespace vantage::bench
