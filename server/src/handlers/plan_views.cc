#include <spdlog/spdlog.h>

#include "handlers/answer_size.h"
#include "handlers/handlers.h"
#include "handlers/session_plan_memory.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {
namespace {

// What the session's scans were warned of, for a plan that cannot go ahead: "every point beyond
// range (2 scans), no misses (1 scan)"; empty when nothing.
std::string WarnedOf(const Session& session) {
  const Session::ReadAccess locked = session.Read();
  std::string text;
  for (const auto& [code, count] : session.warning_counts()) {
    if (!text.empty()) text += ", ";
    text += std::string(ScanWarningName(code)) + " (" + std::to_string(count) +
            (count == 1 ? " scan)" : " scans)");
  }
  return text;
}

// The plan, holding the session only while it reads the model: once the plan scores from its
// snapshots alone, scans of the session go on.
StatusOr<PlannedViews> PlanOnTheSession(Call& call, const Session& session,
                                        PlanRequest plan_request, const StopCriteria& criteria,
                                        v1::PlanViewsResponse* response) {
  Session::ReadAccess planning = session.Read();
  AddStateNames(planning->robot(), response->mutable_robot_state_names());
  bool released = false;
  plan_request.model_released = [&planning, &released] {
    planning.Unlock();
    released = true;
  };
  StatusOr<PlannedViews> planned =
      (*planning).Plan(call.services().planner, plan_request, criteria, call.stop());
  if (!released) planning.Unlock();
  return planned;
}

}  // namespace

Status PlanViews(Call& call, const v1::PlanViewsRequest& request, v1::PlanViewsResponse* response) {
  const double queue_ms = call.MillisecondsSinceReceived();
  StatusOr<std::shared_ptr<Session>> session =
      call.sessions().Get(request.session_id(), call.tenant());
  if (!session.ok()) return session.status();
  const RobotKind robot = (*session)->config().robot.kind;
  if (request.has_current_robot_pose() && robot != RobotKind::kFreeFlyer) {
    return Status::InvalidArgument(
        std::string("current_robot_pose is a free flyer's body pose; this session's robot is ") +
        RobotKindName(robot) + ": send current_robot_state");
  }
  PlanRequest plan_request;
  StopCriteria criteria;
  VANTAGE_RETURN_IF_ERROR(
      wire::FromProto(request, call.limits().default_engine, &plan_request, &criteria));
  plan_request.max_traced_rays = call.limits().max_plan_rays;
  // The widest view: with a robot state of 16 values (a composed robot's base and a 12-joint arm).
  static const std::size_t view_bytes = [] {
    v1::ScoredView widest;
    widest.mutable_robot_state()->Resize(16, 0.0);
    return MaxElementBytes(widest);
  }();
  VANTAGE_RETURN_IF_ERROR(CheckAnswerFits("top_k", std::size_t(std::max(plan_request.top_k, 0)),
                                          view_bytes, 4096, call.limits().max_message_bytes));
  SessionPlanMemory memory(call.sessions(), **session, call.tenant());
  plan_request.memory = &memory;
  StatusOr<PlannedViews> planned =
      PlanOnTheSession(call, **session, plan_request, criteria, response);
  if (!planned.ok()) {
    if (planned.status().code() != StatusCode::kFailedPrecondition) return planned.status();
    // A plan that cannot go ahead after scans that looked wrong says which they were.
    const std::string warned = WarnedOf(**session);
    if (warned.empty()) return planned.status();
    return Status::FailedPrecondition(planned.status().message() +
                                      "; the session's scans were warned of: " + warned);
  }
  wire::ToProto(*planned, robot, response);
  ViewerPlan shown;
  shown.after_scans = planned->scans;
  for (const ScoredView& view : planned->plan.views) {
    shown.views.emplace_back(view.view.sensor_pose, view.score);
  }
  (*session)->RecordPlan(std::move(shown));
  if (ServerMetrics* metrics = call.services().metrics) {
    metrics->plan_synthesis_seconds.Observe(response->timings().synthesis_ms() / 1000.0);
    metrics->plan_evaluation_seconds.Observe(response->timings().evaluation_ms() / 1000.0);
    metrics->voxel_visits.Add(response->voxel_visits());
  }
  response->mutable_timings()->set_queue_ms(queue_ms);
  return Status::Ok();
}

}  // namespace vantage::server::handlers
