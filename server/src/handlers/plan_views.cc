#include <spdlog/spdlog.h>

#include "handlers/handlers.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {

Status PlanViews(Call& call, const v1::PlanViewsRequest& request, v1::PlanViewsResponse* response) {
  const double queue_ms = call.MillisecondsSinceReceived();
  StatusOr<std::shared_ptr<Session>> session = call.sessions().Get(request.session_id());
  if (!session.ok()) return session.status();
  PlanRequest plan_request;
  StopCriteria criteria;
  VANTAGE_RETURN_IF_ERROR(
      wire::FromProto(request, call.limits().default_engine, &plan_request, &criteria));
  StatusOr<PlannedViews> planned =
      (*session)->Read()->Plan(call.services().planner, plan_request, criteria, call.stop());
  if (!planned.ok()) return planned.status();
  wire::ToProto(*planned, response);
  response->mutable_timings()->set_queue_ms(queue_ms);
  return Status::Ok();
}

}  // namespace vantage::server::handlers
