#include "handlers/answer_size.h"
#include "handlers/handlers.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {

Status EvaluateViews(Call& call, const v1::EvaluateViewsRequest& request,
                     v1::EvaluateViewsResponse* response) {
  StatusOr<std::shared_ptr<Session>> session =
      call.sessions().Get(request.session_id(), call.tenant());
  if (!session.ok()) return session.status();
  if (request.sensor_poses().empty()) return Status::InvalidArgument("sensor_poses is empty");
  if (std::size_t(request.sensor_poses_size()) > call.limits().max_evaluated_views) {
    return Status::ResourceExhausted(
        "sensor_poses holds " + std::to_string(request.sensor_poses_size()) +
        " views; the limit is " + std::to_string(call.limits().max_evaluated_views));
  }
  static const std::size_t view_bytes = MaxElementBytes(v1::ScoredView());
  VANTAGE_RETURN_IF_ERROR(CheckAnswerFits("sensor_poses", std::size_t(request.sensor_poses_size()),
                                          view_bytes, 64, call.limits().max_message_bytes));
  const std::uint64_t rays = std::uint64_t(request.sensor_poses_size()) *
                             (*session)->config().sensor.width *
                             std::uint64_t((*session)->config().sensor.height);
  if (call.limits().max_plan_rays > 0 && rays > call.limits().max_plan_rays) {
    return Status::ResourceExhausted(
        "sensor_poses: " + std::to_string(request.sensor_poses_size()) +
        " views x the sensor's rays = " + std::to_string(rays) +
        " rays to trace, more than the cap of " + std::to_string(call.limits().max_plan_rays));
  }
  std::vector<Pose> poses(std::size_t(request.sensor_poses_size()));
  for (int i = 0; i < request.sensor_poses_size(); ++i) {
    VANTAGE_RETURN_IF_ERROR(wire::FromProto(request.sensor_poses(i),
                                            "sensor_poses[" + std::to_string(i) + "]",
                                            &poses[std::size_t(i)]));
  }
  StatusOr<EngineKind> engine = wire::FromProto(request.engine(), call.limits().default_engine);
  if (!engine.ok()) return engine.status();
  const std::string metric =
      request.metric().name().empty() ? std::string("fig") : request.metric().name();
  const ParamMap params(request.metric().params().begin(), request.metric().params().end());
  const Session::ReadAccess planning = (*session)->Read();
  StatusOr<Planner::Evaluation> evaluation =
      call.services().planner.Evaluate(planning->model(), planning->sensor(), planning->robot(),
                                       poses, metric, params, *engine, call.stop());
  if (!evaluation.ok()) return evaluation.status();
  for (std::size_t i = 0; i < evaluation->views.size(); ++i) {
    wire::ToProto(evaluation->views[i], evaluation->feasible[i], response->add_views());
  }
  response->set_voxel_visits(evaluation->voxel_visits);
  return Status::Ok();
}

}  // namespace vantage::server::handlers
