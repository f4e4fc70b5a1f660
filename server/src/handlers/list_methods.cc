#include "handlers/handlers.h"
#include "vantage/registry.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {

Status ListMethods(Call& call, const v1::ListMethodsRequest&, v1::ListMethodsResponse* response) {
  response->set_max_plan_rays(call.limits().max_plan_rays);
  response->set_max_message_bytes(call.limits().max_message_bytes);
  response->set_max_points(call.limits().max_points);
  for (const SynthesisInfo& info : RegisteredSynthesisMethods()) {
    wire::ToProto(info, response->add_synthesis_methods());
  }
  for (const MetricInfo& info : RegisteredMetrics()) {
    wire::ToProto(info, response->add_metrics());
  }
  for (const RobotKindInfo& info : RobotKinds()) wire::ToProto(info, response->add_robot_kinds());
  return Status::Ok();
}

}  // namespace vantage::server::handlers
