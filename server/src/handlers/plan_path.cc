#include "handlers/handlers.h"
#include "handlers/session_plan_memory.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {

Status PlanPath(Call& call, const v1::PlanPathRequest& request, v1::PlanPathResponse* response) {
  StatusOr<std::shared_ptr<Session>> session =
      call.sessions().Get(request.session_id(), call.tenant());
  if (!session.ok()) return session.status();
  wire::PathQuery query;
  VANTAGE_RETURN_IF_ERROR(wire::FromProto(request, &query));
  const Session::ReadAccess planning = (*session)->Read();
  Pose goal = query.goal_body.value_or(Pose::Identity());
  if (query.goal_sensor) {
    StatusOr<Pose> body = planning->BodyPoseForView(*query.goal_sensor, "goal_sensor_pose");
    if (!body.ok()) return body.status();
    goal = *body;
  }
  SessionPlanMemory memory(call.sessions(), **session, call.tenant());
  StatusOr<Path> path =
      planning->PlanPath(query.start, goal, query.unknown, query.planner, &memory, call.stop());
  if (!path.ok()) return path.status();
  wire::ToProto(*path, response->mutable_path());
  return Status::Ok();
}

}  // namespace vantage::server::handlers
