// An arm's joint-space paths: the straight joint line, or OMPL's RRTConnect over the joint limits
// with every state's links checked by LinkCollision; shortened, re-checked, then costed.
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include "navigation/shortcut.h"
#include "vantage/arm_navigation.h"

namespace vantage {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

// The space's bounds: a wrapping joint's one turn, the others' limits.
std::vector<std::pair<double, double>> Bounds(const std::vector<StateVariable>& variables) {
  std::vector<std::pair<double, double>> bounds;
  for (const StateVariable& v : variables) {
    bounds.emplace_back(v.wraps ? -M_PI : v.min, v.wraps ? M_PI : v.max);
  }
  return bounds;
}

// A wrapping joint's value turned into [-pi, pi], where OMPL's space holds it.
RobotState IntoBounds(const std::vector<StateVariable>& variables, RobotState state) {
  for (std::size_t i = 0; i < state.size(); ++i) {
    if (variables[i].wraps) state[i] = std::remainder(state[i], 2 * M_PI);
  }
  return state;
}

bool AllSegmentsClear(const LinkCollision& collision, const std::vector<RobotState>& states) {
  return internal::AllSegmentsClear(states, [&](const RobotState& a, const RobotState& b) {
    return collision.SegmentIsClear(a, b);
  });
}

std::vector<RobotState> Shortcut(const LinkCollision& collision,
                                 const std::vector<RobotState>& states) {
  return internal::Shortcut(states, [&](const RobotState& a, const RobotState& b) {
    return collision.SegmentIsClear(a, b);
  });
}

std::optional<std::vector<RobotState>> RrtConnect(const LinkCollision& collision,
                                                  const RobotState& start, const RobotState& goal,
                                                  double seconds, const StopCheck& stop) {
  static std::once_flag silence;
  std::call_once(silence, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
  const Robot& robot = collision.body().robot();
  const std::vector<StateVariable> variables = robot.StateSpace();
  const unsigned n = unsigned(variables.size());
  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  const auto limits = Bounds(variables);
  for (unsigned i = 0; i < n; ++i) {
    bounds.setLow(i, limits[i].first);
    bounds.setHigh(i, limits[i].second);
  }
  space->setBounds(bounds);
  og::SimpleSetup setup(space);
  const auto values = [n](const ob::State* state) {
    const double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    return RobotState(v, v + n);
  };
  setup.setStateValidityChecker([&](const ob::State* state) {
    const RobotState q = values(state);
    return robot.IsFeasible(q) && !collision.CollidingLink(q);
  });
  // OMPL checks motions at a fraction of the space's extent (an L2 joint distance); no link point
  // moves more than reach * sqrt(n) * that, which is kept to half a voxel.
  const double step =
      0.5 * collision.grid().resolution() / (collision.body().reach() * std::sqrt(double(n)));
  setup.getSpaceInformation()->setStateValidityCheckingResolution(
      std::min(0.05, step / space->getMaximumExtent()));
  ob::ScopedState<> from(space), to(space);
  const RobotState a = IntoBounds(variables, start), b = IntoBounds(variables, goal);
  for (unsigned i = 0; i < n; ++i) {
    from[i] = a[i];
    to[i] = b[i];
  }
  setup.setStartAndGoalStates(from, to);
  setup.setPlanner(std::make_shared<og::RRTConnect>(setup.getSpaceInformation()));
  const ob::PlannerTerminationCondition until = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(seconds),
      ob::PlannerTerminationCondition([&stop] { return !PollStop(stop).ok(); }));
  if (setup.solve(until) != ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;
  const auto collect = [&](og::PathGeometric& path) {
    std::vector<RobotState> states;
    for (const ob::State* state : path.getStates()) states.push_back(values(state));
    // The caller's own values at the ends (a wrapping joint may have been turned into bounds).
    states.front() = start;
    states.back() = goal;
    return states;
  };
  const std::vector<RobotState> raw = collect(setup.getSolutionPath());
  setup.simplifySolution(std::max(0.05, 0.25 * seconds));
  // Smoothing may cut a corner the checker never saw (ompl#746): checked again, and the
  // unsimplified path kept if a segment fails.
  const std::vector<RobotState> simplified = Shortcut(collision, collect(setup.getSolutionPath()));
  if (AllSegmentsClear(collision, simplified)) return simplified;
  if (AllSegmentsClear(collision, raw)) return raw;
  return std::nullopt;
}

Status NotClear(const LinkCollision& collision, const std::string& what, const RobotState& state) {
  const Robot& robot = collision.body().robot();
  if (!robot.IsFeasible(state)) {
    return Status::FailedPrecondition(what + " is outside the robot's joint limits");
  }
  const std::optional<std::string> link = collision.CollidingLink(state);
  if (!link) return Status::Ok();
  return Status::FailedPrecondition(what + " puts link " + *link +
                                    " in an obstacle (occupied space, or unknown space under the "
                                    "strict policy)");
}

Path MakeJointPath(const LinkCollision& collision, std::vector<RobotState> states) {
  const Robot& robot = collision.body().robot();
  Path path;
  path.min_clearance = std::numeric_limits<double>::infinity();
  std::unordered_set<std::uint32_t> unknown;
  for (std::size_t i = 0; i < states.size(); ++i) {
    path.waypoints.push_back(robot.SensorPose(states[i]));
    path.min_clearance = std::min(path.min_clearance, collision.Clearance(states[i]));
    if (i == 0) continue;
    path.length += robot.MotionCost(states[i - 1], states[i]);
    for (const RobotState& sample : collision.Samples(states[i - 1], states[i])) {
      collision.AddUnknownCells(sample, &unknown);
    }
  }
  path.unknown_voxels = unknown.size();
  path.map_revision = collision.grid().map_revision();
  path.states = std::move(states);
  return path;
}

}  // namespace

StatusOr<Path> PlanJointPath(const LinkCollision& collision, const RobotState& start,
                             const RobotState& goal, const PathOptions& options,
                             const StopCheck& stop) {
  const Clock::time_point began = Clock::now();
  VANTAGE_RETURN_IF_ERROR(NotClear(collision, "the start", start));
  VANTAGE_RETURN_IF_ERROR(NotClear(collision, "the goal", goal));
  std::vector<RobotState> states;
  std::string planner = "straight";
  if (collision.SegmentIsClear(start, goal)) {
    states = {start, goal};
  } else {
    VANTAGE_RETURN_IF_ERROR(PollStop(stop));
    std::optional<std::vector<RobotState>> found =
        RrtConnect(collision, start, goal, options.time_limit_s, stop);
    VANTAGE_RETURN_IF_ERROR(PollStop(stop));
    if (!found) {
      return Status::NotFound("no joint-space path keeping the links clear was found within " +
                              std::to_string(options.time_limit_s) +
                              " s (navigation.path_time_limit_s)");
    }
    states = std::move(*found);
    planner = "rrt_connect";
  }
  Path path = MakeJointPath(collision, std::move(states));
  path.planner = planner;
  path.planning_ms = std::chrono::duration<double, std::milli>(Clock::now() - began).count();
  return path;
}

}  // namespace vantage
