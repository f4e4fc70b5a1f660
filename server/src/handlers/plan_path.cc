#include "handlers/handlers.h"
#include "handlers/session_plan_memory.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {
namespace {

// A flying robot's body pose for a state the caller gave, named by `field`.
StatusOr<Pose> BodyOfState(const PlanningSession& planning, const RobotState& state,
                           const std::string& field) {
  VANTAGE_RETURN_IF_ERROR(planning.robot().ValidateState(state, field));
  const std::optional<Pose> body = planning.robot().FlyingBodyPose(state);
  if (!body) {
    return Status::InvalidArgument(field + ": the session's robot (" + planning.robot().name() +
                                   ") has no navigation paths");
  }
  return *body;
}

StatusOr<Path> PlanFlyingPath(const PlanningSession& planning, const wire::PathQuery& query,
                              PlanMemory* memory, const StopCheck& stop) {
  Pose start = query.start.value_or(Pose::Identity());
  if (query.start_state) {
    StatusOr<Pose> body = BodyOfState(planning, *query.start_state, "start_robot_state");
    if (!body.ok()) return body.status();
    start = *body;
  }
  Pose goal = query.goal_body.value_or(Pose::Identity());
  if (query.goal_sensor) {
    StatusOr<Pose> body = planning.BodyPoseForView(*query.goal_sensor, "goal_sensor_pose");
    if (!body.ok()) return body.status();
    goal = *body;
  } else if (query.goal_state) {
    StatusOr<Pose> body = BodyOfState(planning, *query.goal_state, "goal_robot_state");
    if (!body.ok()) return body.status();
    goal = *body;
  }
  return planning.PlanPath(start, goal, query.unknown, query.planner, memory, stop);
}

StatusOr<Path> PlanArmPath(const PlanningSession& planning, const wire::PathQuery& query,
                           PlanMemory* memory, const StopCheck& stop) {
  if (!query.start_state) {
    return Status::InvalidArgument(
        "start_robot_state is required for an arm (its joints now); start_robot_pose is a flying "
        "robot's");
  }
  if (query.goal_body) {
    return Status::InvalidArgument(
        "goal_robot_pose is a flying robot's; an arm's goal is goal_sensor_pose or "
        "goal_robot_state");
  }
  return planning.PlanArmPath(*query.start_state, query.goal_state,
                              query.goal_sensor.value_or(Pose::Identity()), query.unknown, memory,
                              stop);
}

}  // namespace

Status PlanPath(Call& call, const v1::PlanPathRequest& request, v1::PlanPathResponse* response) {
  StatusOr<std::shared_ptr<Session>> session =
      call.sessions().Get(request.session_id(), call.tenant());
  if (!session.ok()) return session.status();
  wire::PathQuery query;
  VANTAGE_RETURN_IF_ERROR(wire::FromProto(request, &query));
  const Session::ReadAccess planning = (*session)->Read();
  SessionPlanMemory memory(call.sessions(), **session, call.tenant());
  StatusOr<Path> path = planning->plans_arm_paths()
                            ? PlanArmPath(*planning, query, &memory, call.stop())
                            : PlanFlyingPath(*planning, query, &memory, call.stop());
  if (!path.ok()) return path.status();
  wire::ToProto(*path, response->mutable_path());
  AddStateNames(planning->robot(), response->mutable_robot_state_names());
  return Status::Ok();
}

}  // namespace vantage::server::handlers
