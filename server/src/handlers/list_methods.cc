#include "handlers/handlers.h"
#include "vantage/registry.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {

Status ListMethods(Call&, const v1::ListMethodsRequest&, v1::ListMethodsResponse* response) {
  for (const SynthesisInfo& info : RegisteredSynthesisMethods()) {
    wire::ToProto(info, response->add_synthesis_methods());
  }
  for (const MetricInfo& info : RegisteredMetrics()) {
    wire::ToProto(info, response->add_metrics());
  }
  return Status::Ok();
}

}  // namespace vantage::server::handlers
