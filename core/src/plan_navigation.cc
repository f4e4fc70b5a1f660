#include "plan_navigation.h"

#include <algorithm>
#include <string>
#include <utility>

namespace vantage::internal {

Status ValidateNavigationRequest(const PlanRequest& request) {
  if (request.paths > 10000) return Status::InvalidArgument("paths must be in [0, 10000]");
  if (request.navigation_map == nullptr) {
    if (request.paths > 0 || request.include_unreachable || request.unknown_space) {
      return Status::InvalidArgument(
          "paths, include_unreachable and unknown_space need a session with a navigation map "
          "(navigation.enabled in the session's config)");
    }
    return Status::Ok();
  }
  if (request.paths > 0 && !request.current_state) {
    return Status::InvalidArgument("paths > 0 needs current_robot_pose (where the paths start)");
  }
  return Status::Ok();
}

StatusOr<std::optional<PlanNavigation>> PrepareNavigation(const Robot& robot,
                                                          const PlanRequest& request,
                                                          const StopCheck& stop) {
  if (request.navigation_map == nullptr) return std::optional<PlanNavigation>();
  const PartialModel& map = *request.navigation_map;
  if (request.memory != nullptr) {
    const std::uint64_t bytes = NavigationGrid::BytesFor(map);
    VANTAGE_RETURN_IF_ERROR(request.memory->Reserve(
        bytes, "the plan's navigation snapshot (" + std::to_string(bytes >> 20) + " MiB)"));
  }
  PlanNavigation navigation;
  std::optional<Vec3> clearing_centre;
  if (request.current_state) {
    navigation.start = robot.FlyingBodyPose(*request.current_state);
    if (!navigation.start) {
      return Status::InvalidArgument(robot.name() +
                                     " does not fly: a navigation map is for robots "
                                     "that do (free_flyer, drone)");
    }
    clearing_centre = navigation.start->translation();
  }
  navigation.grid = std::make_unique<NavigationGrid>(
      map, MakeNavigationQuery(request.navigation, request.unknown_space, clearing_centre));
  VANTAGE_RETURN_IF_ERROR(PollStop(stop));
  if (navigation.start && !navigation.grid->IsFree(navigation.start->translation())) {
    const Status refused =
        NotFreeStatus(*navigation.grid, "the start", navigation.start->translation());
    return Status::FailedPrecondition("current_robot_pose: " + refused.message());
  }
  return std::optional<PlanNavigation>(std::move(navigation));
}

namespace {

Vec3 BodyPosition(const Robot& robot, const ScoredView& view) {
  const std::optional<Pose> body = robot.FlyingBodyPose(view.view.state);
  return body ? body->translation() : view.view.sensor_pose.translation();
}

}  // namespace

Status CostByPaths(PlanNavigation& navigation, const Robot& robot, const PlanRequest& request,
                   const StopCheck& stop, std::vector<ScoredView>* views,
                   std::vector<ScoredView>* unreachable) {
  const NavigationGrid& grid = *navigation.grid;
  std::vector<Vec3> positions, goals;
  for (ScoredView& view : *views) {
    positions.push_back(BodyPosition(robot, view));
    view.reachability = grid.Classify(positions.back());
    if (view.reachability == Reachability::kReachable) goals.push_back(positions.back());
  }
  if (navigation.start) {
    StatusOr<std::optional<DistanceField>> field =
        grid.DistancesFrom(navigation.start->translation(), goals, stop);
    if (!field.ok()) return field.status();
    navigation.field = std::move(**field);
    const RobotState& from = *request.current_state;
    for (std::size_t i = 0; i < views->size(); ++i) {
      ScoredView& view = (*views)[i];
      const Vec3& goal = positions[i];
      const double straight = robot.MotionCost(from, view.view.state);
      view.motion_cost = straight;
      if (view.reachability != Reachability::kReachable) continue;
      const std::optional<double> length = navigation.field->PathLength(goal);
      if (!length) {
        view.reachability = Reachability::kNoPath;
        continue;
      }
      // The turning part of the robot's cost stays; the way flown replaces the straight line.
      const double line = (goal - navigation.start->translation()).norm();
      view.motion_cost = std::max(0.0, straight - line) + *length;
    }
  }
  if (request.include_unreachable) return Status::Ok();
  const auto reachable = std::stable_partition(views->begin(), views->end(), [](const auto& v) {
    return v.reachability == Reachability::kReachable;
  });
  std::move(reachable, views->end(), std::back_inserter(*unreachable));
  views->erase(reachable, views->end());
  return Status::Ok();
}

Status AddPaths(const PlanNavigation& navigation, const Robot& robot, const PlanRequest& request,
                const StopCheck& stop, std::vector<ScoredView>* views) {
  if (!navigation.start || request.paths == 0) return Status::Ok();
  PathOptions options;
  options.time_limit_s = request.navigation.path_time_limit_s;
  options.planner = request.path_planner;
  const std::size_t count = std::min<std::size_t>(request.paths, views->size());
  for (std::size_t i = 0; i < count; ++i) {
    ScoredView& view = (*views)[i];
    if (view.reachability != Reachability::kReachable) {
      view.path_error =
          std::string("the view is unreachable: ") + ReachabilityName(view.reachability);
      continue;
    }
    const std::optional<Pose> goal = robot.FlyingBodyPose(view.view.state);
    StatusOr<Path> path =
        PlanPath(*navigation.grid, *navigation.start, goal.value_or(view.view.sensor_pose), options,
                 stop, navigation.field ? &*navigation.field : nullptr);
    if (path.ok()) {
      view.path = std::move(*path);
    } else if (path.status().code() == StatusCode::kCancelled ||
               path.status().code() == StatusCode::kDeadlineExceeded) {
      return path.status();
    } else {
      view.path_error = path.status().message();
    }
  }
  return Status::Ok();
}

}  // namespace vantage::internal
