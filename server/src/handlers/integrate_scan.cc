#include <spdlog/spdlog.h>

#include <chrono>

#include "handlers/handlers.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {

Status IntegrateScan(Call& call, const v1::IntegrateScanRequest& request,
                     v1::IntegrateScanResponse* response) {
  const auto start = std::chrono::steady_clock::now();
  StatusOr<std::shared_ptr<Session>> found = call.sessions().Get(request.session_id());
  if (!found.ok()) return found.status();
  Session& session = **found;
  Scan scan;
  VANTAGE_RETURN_IF_ERROR(wire::FromProto(request, session.config().robot.sensor_mount,
                                          call.limits().max_points, &scan));
  const Session::WriteAccess planning = session.Write();
  if (request.sequence() > 0 && request.sequence() <= session.last_sequence()) {
    // A scan sent again (its answer was lost): it counts once.
    response->set_duplicate(true);
  } else {
    StatusOr<PreparedScan> prepared = planning->Prepare(scan);
    if (!prepared.ok()) return prepared.status();
    // Journaled before it changes the model: what is acknowledged is in the journal, and a failed
    // write leaves the model as it was.
    if (session.files() != nullptr) {
      VANTAGE_RETURN_IF_ERROR(session.files()->Append(request.SerializeAsString()));
    }
    IntegrationOptions options;
    options.pool = &call.services().pool;
    StatusOr<IntegrationStats> stats = planning->Integrate(*prepared, options);
    if (!stats.ok()) return stats.status();
    if (request.sequence() > 0) session.set_last_sequence(request.sequence());
    wire::ToProto(*stats, response);
    if (session.files() != nullptr && session.files()->NeedsCompaction()) {
      // The scan is safe in the journal already; a compaction that fails is tried again later.
      const Status compacted = session.files()->Compact(
          planning->model(), planning->model().scans_integrated(), session.last_sequence());
      if (!compacted.ok()) {
        spdlog::warn("session={} compaction failed: {}", session.id(), compacted.message());
      }
    }
  }
  response->set_integration_ms(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  wire::ToProto(planning->model().Stats(), response->mutable_stats());
  return Status::Ok();
}

}  // namespace vantage::server::handlers
