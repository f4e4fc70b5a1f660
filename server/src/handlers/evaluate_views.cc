#include "handlers/answer_size.h"
#include "handlers/handlers.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {

namespace {

// The views are some, within the call's limits, and their answer fits in a message.
Status CheckTheViewsFit(Call& call, const v1::EvaluateViewsRequest& request,
                        const SensorConfig& sensor, std::size_t count) {
  if (count == 0) return Status::InvalidArgument("sensor_poses and robot_states are empty");
  if (count > call.limits().max_evaluated_views) {
    return Status::ResourceExhausted("sensor_poses and robot_states hold " + std::to_string(count) +
                                     " views; the limit is " +
                                     std::to_string(call.limits().max_evaluated_views))
        .WithSubject("server:max_evaluated_views");
  }
  // The widest view: one with a robot state as long as the longest given.
  v1::ScoredView widest;
  for (const v1::RobotState& state : request.robot_states()) {
    if (state.values_size() > widest.robot_state_size()) {
      widest.mutable_robot_state()->Resize(state.values_size(), 0.0);
    }
  }
  widest.mutable_robot_state()->Resize(std::max(widest.robot_state_size(), 16), 0.0);
  VANTAGE_RETURN_IF_ERROR(CheckAnswerFits("sensor_poses and robot_states", count,
                                          MaxElementBytes(widest), 64,
                                          call.limits().max_message_bytes));
  const std::uint64_t rays = std::uint64_t(count) * sensor.width * std::uint64_t(sensor.height);
  if (call.limits().max_plan_rays > 0 && rays > call.limits().max_plan_rays) {
    return Status::ResourceExhausted("sensor_poses and robot_states: " + std::to_string(count) +
                                     " views x the sensor's rays = " + std::to_string(rays) +
                                     " rays to trace, more than the cap of " +
                                     std::to_string(call.limits().max_plan_rays))
        .WithSubject("server:max_plan_rays");
  }
  return Status::Ok();
}

}  // namespace

Status EvaluateViews(Call& call, const v1::EvaluateViewsRequest& request,
                     v1::EvaluateViewsResponse* response) {
  StatusOr<std::shared_ptr<Session>> session =
      call.sessions().Get(request.session_id(), call.tenant());
  if (!session.ok()) return session.status();
  const std::size_t count =
      std::size_t(request.sensor_poses_size()) + std::size_t(request.robot_states_size());
  VANTAGE_RETURN_IF_ERROR(CheckTheViewsFit(call, request, (*session)->config().sensor, count));
  std::vector<View> views(count);
  for (int i = 0; i < request.sensor_poses_size(); ++i) {
    VANTAGE_RETURN_IF_ERROR(wire::FromProto(request.sensor_poses(i),
                                            "sensor_poses[" + std::to_string(i) + "]",
                                            &views[std::size_t(i)].sensor_pose));
  }
  Session::ReadAccess planning = (*session)->Read();
  for (int i = 0; i < request.robot_states_size(); ++i) {
    RobotState state(request.robot_states(i).values().begin(),
                     request.robot_states(i).values().end());
    VANTAGE_RETURN_IF_ERROR(
        planning->robot().ValidateState(state, "robot_states[" + std::to_string(i) + "]"));
    views[std::size_t(request.sensor_poses_size() + i)].state = std::move(state);
  }
  StatusOr<EngineKind> engine = wire::FromProto(request.engine(), call.limits().default_engine);
  if (!engine.ok()) return engine.status();
  const std::string metric =
      request.metric().name().empty() ? std::string(kDefaultMetric) : request.metric().name();
  const ParamMap params(request.metric().params().begin(), request.metric().params().end());
  AddStateNames(planning->robot(), response->mutable_robot_state_names());
  // Scans of the session go in while the views are scored, as a plan's do: a scan changes only
  // the model, and the evaluation reads its snapshot from then on (the sensor and the robot are
  // the session's for its life).
  bool released = false;
  StatusOr<Planner::Evaluation> evaluation = call.services().planner.Evaluate(
      planning->model(), planning->sensor(), planning->robot(), std::move(views), metric, params,
      *engine, call.stop(), [&planning, &released] {
        planning.Unlock();
        released = true;
      });
  if (!released) planning.Unlock();
  if (!evaluation.ok()) return evaluation.status();
  for (std::size_t i = 0; i < evaluation->views.size(); ++i) {
    wire::ToProto(evaluation->views[i], evaluation->feasible[i], (*session)->config().robot.kind,
                  response->add_views());
  }
  response->set_voxel_visits(evaluation->voxel_visits);
  if (ServerMetrics* metrics = call.services().metrics) {
    metrics->voxel_visits.Add(evaluation->voxel_visits);
  }
  return Status::Ok();
}

}  // namespace vantage::server::handlers
