// Paths through the navigation grid: straight, OMPL's RRTConnect in the position space, or the
// grid's shortest path; shortened, re-checked, then given orientations.
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "navigation/shortcut.h"
#include "vantage/path.h"

namespace vantage {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

std::string Position(const Vec3& p) {
  std::ostringstream text;
  text.precision(3);
  text << std::fixed << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return text.str();
}

bool AllSegmentsFree(const NavigationGrid& grid, const std::vector<Vec3>& points) {
  return internal::AllSegmentsClear(
      points, [&](const Vec3& a, const Vec3& b) { return grid.SegmentIsFree(a, b); });
}

std::vector<Vec3> Shortcut(const NavigationGrid& grid, const std::vector<Vec3>& points) {
  return internal::Shortcut(points,
                            [&](const Vec3& a, const Vec3& b) { return grid.SegmentIsFree(a, b); });
}

double Length(const std::vector<Vec3>& points) {
  double length = 0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

void SilenceOmpl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
}

// RRTConnect in the box's position space; empty unless an exact solution was found in time.
std::optional<std::vector<Vec3>> RrtConnect(const NavigationGrid& grid, const Vec3& start,
                                            const Vec3& goal, double seconds,
                                            const StopCheck& stop) {
  SilenceOmpl();
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int axis = 0; axis < 3; ++axis) {
    bounds.setLow(axis, grid.box().min[axis]);
    bounds.setHigh(axis, grid.box().max[axis]);
  }
  space->setBounds(bounds);
  og::SimpleSetup setup(space);
  const auto position = [](const ob::State* state) {
    const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    return Vec3(values[0], values[1], values[2]);
  };
  setup.setStateValidityChecker(
      [&grid, position](const ob::State* state) { return grid.IsFree(position(state)); });
  // Motions checked at half a voxel, in OMPL's terms a fraction of the space's extent.
  setup.getSpaceInformation()->setStateValidityCheckingResolution(0.5 * grid.resolution() /
                                                                  space->getMaximumExtent());
  ob::ScopedState<> from(space), to(space);
  for (int axis = 0; axis < 3; ++axis) {
    from[axis] = start[axis];
    to[axis] = goal[axis];
  }
  setup.setStartAndGoalStates(from, to);
  setup.setPlanner(std::make_shared<og::RRTConnect>(setup.getSpaceInformation()));
  const ob::PlannerTerminationCondition until = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(seconds),
      ob::PlannerTerminationCondition([&stop] { return !PollStop(stop).ok(); }));
  if (setup.solve(until) != ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;
  const auto collect = [&](og::PathGeometric& path) {
    std::vector<Vec3> points;
    for (const ob::State* state : path.getStates()) points.push_back(position(state));
    return points;
  };
  const std::vector<Vec3> raw = collect(setup.getSolutionPath());
  setup.simplifySolution(std::max(0.05, 0.5 * seconds));
  // Smoothing may cut a corner the checker never saw (ompl#746): every segment is checked again,
  // and the unsimplified path is kept if one fails.
  const std::vector<Vec3> simplified = Shortcut(grid, collect(setup.getSolutionPath()));
  if (AllSegmentsFree(grid, simplified)) return simplified;
  const std::vector<Vec3> shortened = Shortcut(grid, raw);
  if (AllSegmentsFree(grid, shortened)) return shortened;
  return std::nullopt;
}

// Body poses along the points, the orientation turned from the start's to the goal's in
// proportion to the way flown.
Path MakePath(const NavigationGrid& grid, const std::vector<Vec3>& points, const Pose& start,
              const Pose& goal) {
  Path path;
  std::vector<double> along{0.0};
  for (std::size_t i = 1; i < points.size(); ++i) {
    along.push_back(along.back() + (points[i] - points[i - 1]).norm());
  }
  path.length = along.back();
  path.min_clearance = grid.Clearance(points.front());
  const Eigen::Quaterniond from(start.linear()), to(goal.linear());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double share = path.length > 0 ? along[i] / path.length : 1.0;
    path.waypoints.push_back(MakePose(points[i], from.slerp(share, to)));
    if (i > 0) {
      path.min_clearance =
          std::min(path.min_clearance, grid.SegmentClearance(points[i - 1], points[i]));
      path.unknown_voxels += grid.UnknownVoxelsAlong(points[i - 1], points[i]);
    }
  }
  path.waypoints.back() = goal;
  path.map_revision = grid.map_revision();
  return path;
}

}  // namespace

Status NotFreeStatus(const NavigationGrid& grid, const std::string& what, const Vec3& position) {
  const Reachability why = grid.Classify(position);
  std::ostringstream text;
  text.precision(3);
  text << what << " " << Position(position) << " is " << ReachabilityName(why);
  if (why == Reachability::kTooClose) {
    text << " (clearance " << grid.Clearance(position) << " m, body radius "
         << grid.query().body_radius << " m)";
  }
  if (why == Reachability::kUnknown) text << " (the strict policy: unknown space is an obstacle)";
  return Status::FailedPrecondition(text.str());
}

const char* PathPlannerName(PathPlanner planner) {
  return planner == PathPlanner::kGrid ? "grid" : "rrt_connect";
}

StatusOr<PathPlanner> PathPlannerFromName(const std::string& name) {
  if (name == "rrt_connect" || name.empty()) return PathPlanner::kRrtConnect;
  if (name == "grid") return PathPlanner::kGrid;
  return Status::InvalidArgument("path_planner must be one of: rrt_connect, grid; got '" +
                                 name.substr(0, 40) + "'");
}

StatusOr<Path> PlanPath(const NavigationGrid& grid, const Pose& start, const Pose& goal,
                        const PathOptions& options, const StopCheck& stop,
                        const DistanceField* distances) {
  const Clock::time_point began = Clock::now();
  const Vec3 from = start.translation(), to = goal.translation();
  if (!grid.IsFree(from)) return NotFreeStatus(grid, "the start", from);
  if (!grid.IsFree(to)) return NotFreeStatus(grid, "the goal", to);
  std::vector<Vec3> points;
  std::string planner = "straight";
  if (grid.SegmentIsFree(from, to)) {
    points = {from, to};
  } else {
    // The grid says first whether any path exists, so that an unreachable goal costs one search
    // instead of the sampling planner's whole time limit.
    std::vector<Vec3> grid_path;
    if (distances != nullptr && distances->start() == from) {
      grid_path = distances->GridPath(to);
    } else {
      StatusOr<std::optional<DistanceField>> field = grid.DistancesFrom(from, {to}, stop);
      if (!field.ok()) return field.status();
      grid_path = (*field)->GridPath(to);
    }
    if (grid_path.empty()) {
      return Status::NotFound("no path through free space leads from the start " + Position(from) +
                              " to the goal " + Position(to) +
                              ": the goal's free space is not connected to the start's");
    }
    // The grid's path, shortened: the fallback, and the yardstick of the sampling planner's.
    std::vector<Vec3> shortened = Shortcut(grid, grid_path);
    if (!AllSegmentsFree(grid, shortened)) shortened.clear();
    planner = "grid";
    points = shortened;
    if (options.planner == PathPlanner::kRrtConnect) {
      const double elapsed = std::chrono::duration<double>(Clock::now() - began).count();
      std::optional<std::vector<Vec3>> found =
          RrtConnect(grid, from, to, std::max(0.01, options.time_limit_s - elapsed), stop);
      VANTAGE_RETURN_IF_ERROR(PollStop(stop));
      // RRTConnect's simplified paths may still wander (up to 40 % longer than the grid's in the
      // tests): the shorter of the two is flown.
      if (found && (points.empty() || Length(*found) < Length(points))) {
        points = std::move(*found);
        planner = "rrt_connect";
      }
    }
    if (points.empty()) {
      return Status::NotFound("no path from the start " + Position(from) + " to the goal " +
                              Position(to) + " was found within " +
                              std::to_string(options.time_limit_s) +
                              " s (navigation.path_time_limit_s)");
    }
  }
  Path path = MakePath(grid, points, start, goal);
  path.planner = planner;
  path.planning_ms = std::chrono::duration<double, std::milli>(Clock::now() - began).count();
  return path;
}

}  // namespace vantage
