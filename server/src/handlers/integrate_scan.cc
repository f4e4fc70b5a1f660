#include <chrono>

#include "handlers/handlers.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {

Status IntegrateScan(Call& call, const v1::IntegrateScanRequest& request,
                     v1::IntegrateScanResponse* response) {
  const auto start = std::chrono::steady_clock::now();
  StatusOr<std::shared_ptr<Session>> session = call.sessions().Get(request.session_id());
  if (!session.ok()) return session.status();
  Scan scan;
  VANTAGE_RETURN_IF_ERROR(wire::FromProto(request, (*session)->config().robot.sensor_mount,
                                          call.limits().max_points, &scan));
  IntegrationOptions options;
  options.pool = &call.services().pool;
  const Session::WriteAccess planning = (*session)->Write();
  StatusOr<IntegrationStats> stats = planning->Integrate(scan, options);
  if (!stats.ok()) return stats.status();
  wire::ToProto(*stats, response);
  response->set_integration_ms(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  wire::ToProto(planning->model().Stats(), response->mutable_stats());
  return Status::Ok();
}

}  // namespace vantage::server::handlers
