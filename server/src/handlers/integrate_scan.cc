#include <spdlog/spdlog.h>

#include <chrono>

#include "handlers/handlers.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {

Status IntegrateScan(Call& call, const v1::IntegrateScanRequest& request,
                     v1::IntegrateScanResponse* response) {
  const auto start = std::chrono::steady_clock::now();
  StatusOr<std::shared_ptr<Session>> found =
      call.sessions().Get(request.session_id(), call.tenant());
  if (!found.ok()) return found.status();
  Session& session = **found;
  if (request.has_robot_pose() && session.config().robot.kind != RobotKind::kFreeFlyer) {
    return Status::InvalidArgument(
        std::string("robot_pose is a free flyer's body pose; this session's robot is ") +
        RobotKindName(session.config().robot.kind) + ": send sensor_pose");
  }
  Scan scan;
  VANTAGE_RETURN_IF_ERROR(wire::FromProto(request, session.config().robot.sensor_mount,
                                          call.limits().max_points, &scan));
  // Rays are bounded before any work: in the workspace by the box, elsewhere by max_ray_m.
  const IntegrationRegion region = scan.region.value_or(session.config().model.integration_region);
  bool range_cut = false;
  if (region == IntegrationRegion::kEverywhere) {
    const double range = scan.max_range.value_or(session.config().sensor.max_depth);
    if (!(range > 0) || range > call.limits().max_ray_m) {
      scan.max_range = call.limits().max_ray_m;
      range_cut = true;
    }
  }
  const Session::WriteAccess planning = session.Write();
  if (request.sequence() > 0 && request.sequence() <= session.last_sequence()) {
    // A scan sent again (its answer was lost): it counts once.
    response->set_duplicate(true);
  } else {
    StatusOr<PreparedScan> prepared = planning->Prepare(scan);
    if (!prepared.ok()) return prepared.status();
    // What the model could grow by is set aside first: a scan that could pass a budget changes
    // nothing.
    std::uint64_t growth = planning->model().GrowthBoundBytes(
        prepared->points, prepared->misses, prepared->origin, prepared->max_range, prepared->region,
        session.model_bytes());
    // A plan scoring or a voxel stream reading the kept snapshot holds its cells: the scan copies
    // them first.
    growth += planning->model().SnapshotCopyBytes();
    if (const PartialModel* navigation = planning->navigation_map()) {
      growth += navigation->GrowthBoundBytes(prepared->points, prepared->misses, prepared->origin,
                                             prepared->max_range, IntegrationRegion::kWorkspace, 0);
    }
    StatusOr<SessionStore::Reservation> reserved =
        call.sessions().Reserve(session, call.tenant(), growth);
    if (!reserved.ok()) return reserved.status();
    // Journaled before it changes the model: what is acknowledged is in the journal, and a failed
    // write leaves the model as it was.
    if (session.files() != nullptr) {
      // With the range it was integrated with, so that a replay gives the same model whatever
      // max_ray_m the server restarts with: a later value of a field wins when messages are
      // concatenated, so the cut range is appended rather than the request copied.
      std::string record = request.SerializeAsString();
      if (range_cut) {
        v1::IntegrateScanRequest cut;
        cut.set_max_range(*scan.max_range);
        record += cut.SerializeAsString();
      }
      VANTAGE_RETURN_IF_ERROR(session.files()->Append(record));
    }
    // Kept from the scan before: a pass over the workspace's voxels is not made twice a scan.
    const ModelStats before = session.StatsAfterLastScan(*planning);
    IntegrationOptions options;
    options.pool = &call.services().pool;
    StatusOr<IntegrationStats> stats = planning->Integrate(*prepared, options);
    session.UpdateMemory(planning->MemoryBytes());
    if (!stats.ok()) return stats.status();
    if (request.sequence() > 0) session.set_last_sequence(request.sequence());
    wire::ToProto(*stats, response);
    const ModelStats after = planning->model().Stats();
    session.set_stats_after_last_scan(after);
    session.RecordScan({prepared->sensor_pose, stats->points, after.occupied, after.unknown});
    v1::ClassChange* changed = response->mutable_changed();
    changed->set_occupied(std::int64_t(after.occupied) - std::int64_t(before.occupied));
    changed->set_free(std::int64_t(after.free) - std::int64_t(before.free));
    changed->set_unknown(std::int64_t(after.unknown) - std::int64_t(before.unknown));
    session.CountWarnings(stats->warnings);
    if (ServerMetrics* metrics = call.services().metrics) {
      metrics->scans_integrated.Add();
      metrics->scan_points.Add(stats->points);
      metrics->scan_warnings.Add(stats->warnings.size());
    }
    for (const ScanWarning& warning : stats->warnings) {
      spdlog::warn("session={} scan {}: {}", session.id(), planning->model().scans_integrated(),
                   warning.message);
    }
    if (session.files() != nullptr && session.files()->NeedsCompaction()) {
      // The scan is safe in the journal already; a compaction that fails is tried again later.
      const Status compacted =
          session.files()->Compact(planning->model(), planning->navigation_map(),
                                   planning->model().scans_integrated(), session.last_sequence());
      if (!compacted.ok()) {
        if (ServerMetrics* metrics = call.services().metrics) {
          metrics->state.compaction_failures.Add();
        }
        spdlog::warn("session={} compaction failed: {}", session.id(), compacted.message());
      }
    }
  }
  response->set_integration_ms(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  wire::ToProto(session.StatsAfterLastScan(*planning), response->mutable_stats());
  return Status::Ok();
}

}  // namespace vantage::server::handlers
