// Navigation maps and paths, both ways.
#include <string>

#include "vantage/wire/conversions.h"

namespace vantage::wire {

Status FromProto(const v1::NavigationConfig& proto, NavigationConfig* config) {
  *config = NavigationConfig{};
  config->enabled = proto.enabled();
  config->resolution = proto.resolution();
  if (proto.has_box()) {
    Box box;
    VANTAGE_RETURN_IF_ERROR(FromProto(proto.box(), "navigation.box", &box));
    config->box = box;
  }
  if (proto.has_body_radius()) config->body_radius = proto.body_radius();
  StatusOr<std::optional<UnknownSpace>> unknown = FromProto(proto.unknown(), "navigation.unknown");
  if (!unknown.ok()) return unknown.status();
  if (*unknown) config->unknown = **unknown;
  if (proto.has_clearing_radius()) config->clearing_radius = proto.clearing_radius();
  if (proto.has_path_time_limit_s()) config->path_time_limit_s = proto.path_time_limit_s();
  if (proto.has_link_radius()) config->link_radius = proto.link_radius();
  return Status::Ok();
}

void ToProto(const NavigationConfig& config, v1::NavigationConfig* proto) {
  proto->set_enabled(config.enabled);
  proto->set_resolution(config.resolution);
  if (config.box) ToProto(*config.box, proto->mutable_box());
  proto->set_body_radius(config.body_radius);
  proto->set_unknown(ToProto(config.unknown));
  proto->set_clearing_radius(config.clearing_radius);
  proto->set_path_time_limit_s(config.path_time_limit_s);
  proto->set_link_radius(config.link_radius);
}

StatusOr<std::optional<UnknownSpace>> FromProto(v1::UnknownSpace unknown,
                                                const std::string& field) {
  switch (unknown) {
    case v1::UNKNOWN_SPACE_UNSPECIFIED:
      return std::optional<UnknownSpace>();
    case v1::UNKNOWN_SPACE_OBSTACLE:
      return std::optional<UnknownSpace>(UnknownSpace::kObstacle);
    case v1::UNKNOWN_SPACE_FREE:
      return std::optional<UnknownSpace>(UnknownSpace::kFree);
    default:
      return Status::InvalidArgument(field + " " + std::to_string(int(unknown)) +
                                     " is not one of the UnknownSpace values");
  }
}

v1::UnknownSpace ToProto(UnknownSpace unknown) {
  return unknown == UnknownSpace::kFree ? v1::UNKNOWN_SPACE_FREE : v1::UNKNOWN_SPACE_OBSTACLE;
}

StatusOr<PathPlanner> FromProto(v1::PathPlanner planner, const std::string& field) {
  switch (planner) {
    case v1::PATH_PLANNER_UNSPECIFIED:
    case v1::PATH_PLANNER_RRT_CONNECT:
      return PathPlanner::kRrtConnect;
    case v1::PATH_PLANNER_GRID:
      return PathPlanner::kGrid;
    default:
      return Status::InvalidArgument(field + " " + std::to_string(int(planner)) +
                                     " is not one of the PathPlanner values");
  }
}

v1::PathPlanner ToProto(PathPlanner planner) {
  return planner == PathPlanner::kGrid ? v1::PATH_PLANNER_GRID : v1::PATH_PLANNER_RRT_CONNECT;
}

v1::Reachability ToProto(Reachability reachability) {
  switch (reachability) {
    case Reachability::kReachable:
      return v1::REACHABILITY_REACHABLE;
    case Reachability::kOutsideMap:
      return v1::REACHABILITY_OUTSIDE_MAP;
    case Reachability::kOccupied:
      return v1::REACHABILITY_OCCUPIED;
    case Reachability::kUnknown:
      return v1::REACHABILITY_UNKNOWN;
    case Reachability::kTooClose:
      return v1::REACHABILITY_TOO_CLOSE;
    case Reachability::kNoPath:
      return v1::REACHABILITY_NO_PATH;
    case Reachability::kInCollision:
      return v1::REACHABILITY_IN_COLLISION;
  }
  return v1::REACHABILITY_UNSPECIFIED;
}

Reachability FromProto(v1::Reachability reachability) {
  switch (reachability) {
    case v1::REACHABILITY_OUTSIDE_MAP:
      return Reachability::kOutsideMap;
    case v1::REACHABILITY_OCCUPIED:
      return Reachability::kOccupied;
    case v1::REACHABILITY_UNKNOWN:
      return Reachability::kUnknown;
    case v1::REACHABILITY_TOO_CLOSE:
      return Reachability::kTooClose;
    case v1::REACHABILITY_NO_PATH:
      return Reachability::kNoPath;
    case v1::REACHABILITY_IN_COLLISION:
      return Reachability::kInCollision;
    default:
      return Reachability::kReachable;
  }
}

void ToProto(const Path& path, v1::Path* proto) {
  for (const Pose& waypoint : path.waypoints) ToProto(waypoint, proto->add_waypoints());
  proto->set_length(path.length);
  proto->set_min_clearance(path.min_clearance);
  proto->set_unknown_voxels(path.unknown_voxels);
  proto->set_map_revision(path.map_revision);
  proto->set_planning_ms(path.planning_ms);
  proto->set_planner(path.planner);
  for (const std::vector<double>& state : path.states) {
    v1::RobotState* values = proto->add_states();
    for (double value : state) values->add_values(value);
  }
}

Status FromProto(const v1::Path& proto, const std::string& field, Path* path) {
  *path = Path{};
  for (int i = 0; i < proto.waypoints_size(); ++i) {
    VANTAGE_RETURN_IF_ERROR(FromProto(proto.waypoints(i),
                                      field + ".waypoints[" + std::to_string(i) + "]",
                                      &path->waypoints.emplace_back()));
  }
  path->length = proto.length();
  path->min_clearance = proto.min_clearance();
  path->unknown_voxels = proto.unknown_voxels();
  path->map_revision = proto.map_revision();
  path->planning_ms = proto.planning_ms();
  path->planner = proto.planner();
  for (const v1::RobotState& state : proto.states()) {
    path->states.emplace_back(state.values().begin(), state.values().end());
  }
  return Status::Ok();
}

Status FromProto(const v1::PlanPathRequest& proto, PathQuery* query) {
  *query = PathQuery{};
  if (proto.has_start_robot_pose() == (proto.start_robot_state_size() > 0)) {
    return Status::InvalidArgument(
        "one of start_robot_pose (a flying robot's body pose now) and start_robot_state (the "
        "robot's state now) is required");
  }
  if (proto.has_start_robot_pose()) {
    Pose start;
    VANTAGE_RETURN_IF_ERROR(FromProto(proto.start_robot_pose(), "start_robot_pose", &start));
    query->start = start;
  } else {
    query->start_state.emplace(proto.start_robot_state().begin(), proto.start_robot_state().end());
  }
  Pose goal;
  switch (proto.goal_case()) {
    case v1::PlanPathRequest::kGoalRobotPose:
      VANTAGE_RETURN_IF_ERROR(FromProto(proto.goal_robot_pose(), "goal_robot_pose", &goal));
      query->goal_body = goal;
      break;
    case v1::PlanPathRequest::kGoalSensorPose:
      VANTAGE_RETURN_IF_ERROR(FromProto(proto.goal_sensor_pose(), "goal_sensor_pose", &goal));
      query->goal_sensor = goal;
      break;
    case v1::PlanPathRequest::kGoalRobotState:
      query->goal_state.emplace(proto.goal_robot_state().values().begin(),
                                proto.goal_robot_state().values().end());
      break;
    default:
      return Status::InvalidArgument(
          "goal_robot_pose, goal_sensor_pose or goal_robot_state is required (where the path "
          "ends)");
  }
  StatusOr<std::optional<UnknownSpace>> unknown = FromProto(proto.unknown_space(), "unknown_space");
  if (!unknown.ok()) return unknown.status();
  query->unknown = *unknown;
  StatusOr<PathPlanner> planner = FromProto(proto.path_planner(), "path_planner");
  if (!planner.ok()) return planner.status();
  query->planner = *planner;
  return Status::Ok();
}

}  // namespace vantage::wire
