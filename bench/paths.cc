#include "paths.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <vector>

#include "arm_paths.h"
#include "scenes.h"
#include "vantage/path.h"
#include "vantage/sim/objects.h"

namespace vantage::bench {
namespace {

// The session of the demo's loop: the bunny at 1 cm, a 5 m navigation box at 5 cm, a body of
// 0.15 m, scanned from `views` views around it.
PlanningSession ScannedSession(const sim::RangeSimulator& simulator, int views, int width,
                               int height) {
  SessionConfig config = MakeConfig(0.01, 0.6, width, height);
  config.robot.position_limits = Box{Vec3::Constant(-2.5), Vec3::Constant(2.5)};
  config.navigation.enabled = true;
  config.navigation.resolution = 0.05;
  config.navigation.body_radius = 0.15;
  PlanningSession session = PlanningSession::Create(config).value();
  for (int i = 0; i < views; ++i) {
    const double angle = 2.0 * M_PI * i / views;
    const Pose pose = LookAt(
        Vec3(std::cos(angle), std::sin(angle), 0.4 * std::sin(3.0 * angle + 0.5)), Vec3::Zero());
    (void)session.Integrate(BunnyScan(simulator, config, pose));
  }
  return session;
}

struct PlannerFigures {
  int tried = 0, found = 0, straight = 0;
  std::vector<double> ms, over_straight, over_grid;
  double least_clearance = 1e9;
  int not_free = 0;  // paths with a segment the map does not hold free (must stay 0)
};

void PrintFigures(const char* name, const PlannerFigures& f) {
  std::printf(
      "  %-12s success %3d/%3d (%d straight)  time median %6.2f ms  p95 %6.2f ms  length/straight "
      "median %.3f p95 %.3f  length/grid-optimal median %.3f p95 %.3f  least clearance %.3f m\n",
      name, f.found, f.tried, f.straight, Percentile(f.ms, 0.5), Percentile(f.ms, 0.95),
      Percentile(f.over_straight, 0.5), Percentile(f.over_straight, 0.95),
      Percentile(f.over_grid, 0.5), Percentile(f.over_grid, 0.95), f.least_clearance);
}

}  // namespace

int RunPaths(bool quick) {
  const std::optional<sim::Mesh> mesh = BenchMesh(quick);
  if (!mesh) return 1;
  const sim::RangeSimulator simulator(*mesh);
  const PlanningSession session = ScannedSession(simulator, quick ? 3 : 6, 160, 120);
  ThreadPool pool(2);
  const Planner planner(pool);
  const Pose start_sensor = kFirstView;
  const Pose start = start_sensor * session.config().robot.sensor_mount.inverse();
  std::printf(
      "paths: the bunny scanned from %d views, navigation map %.2f m voxels over 5 m, body "
      "radius %.2f m, strict policy, clearing radius %.1f m\n",
      quick ? 3 : 6, session.config().navigation.resolution,
      session.config().navigation.body_radius, session.config().navigation.clearing_radius);

  // 1. A plan's costing of every candidate against its evaluation, 320 candidates.
  PlanRequest request;
  request.metric = "fig";  // as the baseline was measured
  request.synthesis_params = {{"count", quick ? "64" : "320"}, {"radius", "1.0"}};
  request.top_k = 10;
  request.current_state = FreeFlyer::StateOfBodyPose(start);
  const int runs = quick ? 1 : 5;
  std::vector<double> navigation_ms, evaluation_ms, total_ms;
  std::size_t unreachable = 0, feasible = 0;
  for (int run = 0; run < runs; ++run) {
    StatusOr<PlannedViews> plan = session.Plan(planner, request, StopCriteria{});
    if (!plan.ok()) {
      std::fprintf(stderr, "vantage-bench: %s\n", plan.status().message().c_str());
      return 1;
    }
    navigation_ms.push_back(plan->plan.timings.navigation_ms);
    evaluation_ms.push_back(plan->plan.timings.evaluation_ms);
    total_ms.push_back(plan->plan.timings.total_ms);
    unreachable = plan->plan.unreachable.size();
    feasible = plan->plan.feasible;
  }
  std::printf(
      "  plan of %s candidates (%zu feasible, %zu unreachable): costing every candidate %.1f ms "
      "(snapshot and one Dijkstra pass), evaluation %.1f ms, plan %.1f ms (medians of %d)\n",
      request.synthesis_params["count"].c_str(), feasible, unreachable,
      Percentile(navigation_ms, 0.5), Percentile(evaluation_ms, 0.5), Percentile(total_ms, 0.5),
      runs);

  // 2. Paths from the first view to free positions drawn in the navigation box.
  const NavigationQuery query =
      MakeNavigationQuery(session.config().navigation, std::nullopt, start.translation());
  const Clock::time_point snapshot = Clock::now();
  const NavigationGrid grid(*session.navigation_map(), query);
  std::printf("  navigation snapshot %.1f ms\n", MillisecondsSince(snapshot));
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-1.4, 1.4);
  std::vector<Vec3> goals;
  while (int(goals.size()) < (quick ? 10 : 100)) {
    const Vec3 p(coordinate(random), coordinate(random), coordinate(random));
    if (grid.IsFree(p) && p.norm() > 0.5) goals.push_back(p);
  }
  StatusOr<std::optional<DistanceField>> field = grid.DistancesFrom(start.translation(), goals);
  if (!field.ok() || !field->has_value()) return 1;
  int failures = 0;
  for (const PathPlanner kind : {PathPlanner::kRrtConnect, PathPlanner::kGrid}) {
    PlannerFigures figures;
    PathOptions options;
    options.planner = kind;
    options.time_limit_s = 0.5;
    for (const Vec3& goal : goals) {
      const std::optional<double> optimal = (*field)->PathLength(goal);
      if (!optimal) continue;  // not connected: no planner can
      ++figures.tried;
      const Clock::time_point began = Clock::now();
      StatusOr<Path> path =
          PlanPath(grid, start, MakePose(goal, Eigen::Quaterniond(start.linear())), options);
      const double ms = MillisecondsSince(began);
      if (!path.ok()) continue;
      ++figures.found;
      figures.straight += path->planner == "straight";
      figures.ms.push_back(ms);
      const double line = (goal - start.translation()).norm();
      figures.over_straight.push_back(path->length / line);
      if (path->planner != "straight") figures.over_grid.push_back(path->length / *optimal);
      figures.least_clearance = std::min(figures.least_clearance, path->min_clearance);
      for (std::size_t i = 1; i < path->waypoints.size(); ++i) {
        figures.not_free += !grid.SegmentIsFree(path->waypoints[i - 1].translation(),
                                                path->waypoints[i].translation());
      }
    }
    PrintFigures(PathPlannerName(kind), figures);
    failures += figures.not_free;
  }
  std::printf(
      "  (length/grid-optimal over the paths that are not straight: the shortest "
      "26-neighbour grid path's length)\n");
  failures += RunArmPaths(quick, simulator);
  return failures == 0 ? 0 : 1;
}

}  // namespace vantage::bench
