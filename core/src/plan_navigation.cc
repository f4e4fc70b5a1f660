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
  if (request.visiting_paths && !request.current_state) {
    return Status::InvalidArgument(
        "visiting_paths needs current_robot_pose (where the first leg starts)");
  }
  return Status::Ok();
}

namespace {

// An arm's snapshot: the grid (its clearing sphere about the sensor now) and the links' world.
StatusOr<std::optional<PlanNavigation>> PrepareArm(const Robot& robot, const PlanRequest& request,
                                                   const StopCheck& stop) {
  // What the links hold now is the arm's own space (its base's table, its links as the camera
  // saw them): without the state the map cannot tell the arm from an obstacle.
  if (!request.current_state) {
    return Status::InvalidArgument(
        "an arm's plan in a navigation map needs current_robot_state (the joints now)");
  }
  PlanNavigation navigation;
  const RobotState& now = *request.current_state;
  navigation.grid = std::make_unique<NavigationGrid>(
      *request.navigation_map, MakeNavigationQuery(request.navigation, request.unknown_space,
                                                   robot.SensorPose(now).translation()));
  VANTAGE_RETURN_IF_ERROR(PollStop(stop));
  // The cells the links hold now are cleared, so the current state itself is never in collision.
  navigation.links = std::make_unique<LinkCollision>(*navigation.grid, request.link_body, now);
  return std::optional<PlanNavigation>(std::move(navigation));
}

}  // namespace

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
  if (request.link_body) return PrepareArm(robot, request, stop);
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

// An arm's candidates: clear links, or another solution for the view whose links are clear.
Status CheckArmViews(const LinkCollision& links, const Robot& robot, const StopCheck& stop,
                     std::vector<ScoredView>* views) {
  const auto clear = [&links](const RobotState& state) { return !links.CollidingLink(state); };
  for (ScoredView& view : *views) {
    VANTAGE_RETURN_IF_ERROR(PollStop(stop));
    view.reachability = Reachability::kReachable;
    if (clear(view.view.state)) continue;
    const std::optional<RobotState> other =
        robot.StateForSensorPoseWhere(view.view.sensor_pose, clear);
    if (!other) {
      view.reachability = Reachability::kInCollision;
      continue;
    }
    view.view.state = *other;
    view.view.sensor_pose = robot.ReachedSensorPose(*other, view.view.sensor_pose);
  }
  return Status::Ok();
}

void SetAside(const PlanRequest& request, std::vector<ScoredView>* views,
              std::vector<ScoredView>* unreachable) {
  if (request.include_unreachable) return;
  const auto reachable = std::stable_partition(views->begin(), views->end(), [](const auto& v) {
    return v.reachability == Reachability::kReachable;
  });
  std::move(reachable, views->end(), std::back_inserter(*unreachable));
  views->erase(reachable, views->end());
}

}  // namespace

Status CostByPaths(PlanNavigation& navigation, const Robot& robot, const PlanRequest& request,
                   const StopCheck& stop, std::vector<ScoredView>* views,
                   std::vector<ScoredView>* unreachable) {
  if (navigation.links) {
    VANTAGE_RETURN_IF_ERROR(CheckArmViews(*navigation.links, robot, stop, views));
    for (ScoredView& view : *views) {  // an arm's plan has a current state (PrepareArm)
      view.motion_cost = robot.MotionCost(*request.current_state, view.view.state);
    }
    SetAside(request, views, unreachable);
    return Status::Ok();
  }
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
  SetAside(request, views, unreachable);
  return Status::Ok();
}

namespace {

PathOptions OptionsOf(const PlanRequest& request) {
  PathOptions options;
  options.time_limit_s = request.navigation.path_time_limit_s;
  options.planner = request.path_planner;
  return options;
}

bool Stopped(const Status& status) {
  return status.code() == StatusCode::kCancelled || status.code() == StatusCode::kDeadlineExceeded;
}

// One leg: a flying body's path from `from` to `to`, or an arm's joint-space path.
StatusOr<Path> Leg(const PlanNavigation& navigation, const Robot& robot, const PlanRequest& request,
                   const StopCheck& stop, const RobotState& from, const RobotState& to,
                   bool from_start) {
  if (navigation.links) {
    return PlanJointPath(*navigation.links, from, to, OptionsOf(request), stop);
  }
  const Pose start = from_start ? *navigation.start : *robot.FlyingBodyPose(from);
  const DistanceField* field = from_start && navigation.field ? &*navigation.field : nullptr;
  return PlanPath(*navigation.grid, start, *robot.FlyingBodyPose(to), OptionsOf(request), stop,
                  field);
}

bool HasStart(const PlanNavigation& navigation, const PlanRequest& request) {
  return request.current_state && (navigation.start || navigation.links);
}

Status AddVisitingPaths(const PlanNavigation& navigation, const Robot& robot,
                        const PlanRequest& request, const StopCheck& stop, PlanResult* result) {
  if (!request.visiting_paths || !HasStart(navigation, request)) return Status::Ok();
  const RobotState* from = &*request.current_state;
  for (std::size_t leg = 0; leg < result->visiting_order.size(); ++leg) {
    const ScoredView& view = result->views[result->visiting_order[leg]];
    StatusOr<Path> path = Leg(navigation, robot, request, stop, *from, view.view.state, leg == 0);
    if (!path.ok()) {
      if (Stopped(path.status())) return path.status();
      result->visiting_paths_error = "leg " + std::to_string(leg) + " (to view " +
                                     std::to_string(result->visiting_order[leg]) +
                                     "): " + path.status().message();
      return Status::Ok();
    }
    result->visiting_paths.push_back(std::move(*path));
    from = &view.view.state;
  }
  return Status::Ok();
}

}  // namespace

Status AddPaths(const PlanNavigation& navigation, const Robot& robot, const PlanRequest& request,
                const StopCheck& stop, PlanResult* result) {
  if (!HasStart(navigation, request)) return Status::Ok();
  std::vector<ScoredView>& views = result->views;
  const std::size_t count = std::min<std::size_t>(request.paths, views.size());
  for (std::size_t i = 0; i < count; ++i) {
    ScoredView& view = views[i];
    if (view.reachability != Reachability::kReachable) {
      view.path_error =
          std::string("the view is unreachable: ") + ReachabilityName(view.reachability);
      continue;
    }
    StatusOr<Path> path =
        Leg(navigation, robot, request, stop, *request.current_state, view.view.state, true);
    if (path.ok()) {
      view.path = std::move(*path);
    } else if (Stopped(path.status())) {
      return path.status();
    } else {
      view.path_error = path.status().message();
    }
  }
  return AddVisitingPaths(navigation, robot, request, stop, result);
}

}  // namespace vantage::internal
