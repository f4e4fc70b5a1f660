// Scans on the wire: packed points, the scan request and its answer, the integration region.
#include <bit>
#include <cmath>
#include <cstring>
#include <utility>

#include "vantage/wire/conversions.h"

namespace vantage::wire {

Status PointsFromBytes(const std::string& bytes, const std::string& field, std::size_t max_points,
                       std::vector<Vec3>* points) {
  if (bytes.empty()) return Status::InvalidArgument(field + " is empty");
  if (bytes.size() % 12 != 0) {
    return Status::InvalidArgument(field + " holds " + std::to_string(bytes.size()) +
                                   " bytes, not a multiple of 12 (float32 x, y, z per point)");
  }
  const std::size_t count = bytes.size() / 12;
  if (count > max_points) {
    return Status::ResourceExhausted(field + " holds " + std::to_string(count) +
                                     " points; the limit is " + std::to_string(max_points))
        .WithSubject("server:max_points");
  }
  points->resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    float xyz[3];
    std::memcpy(xyz, bytes.data() + 12 * i, sizeof(xyz));
    (*points)[i] = Vec3(xyz[0], xyz[1], xyz[2]);
  }
  return Status::Ok();
}

std::string PointsToBytes(const std::vector<Vec3>& points) {
  std::string bytes(points.size() * 12, '\0');
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float xyz[3] = {float(points[i].x()), float(points[i].y()), float(points[i].z())};
    std::memcpy(bytes.data() + 12 * i, xyz, sizeof(xyz));
  }
  return bytes;
}

Status FromProto(const v1::IntegrateScanRequest& proto, const Pose& sensor_mount,
                 std::size_t max_points, Scan* scan) {
  *scan = Scan{};
  if (proto.frame() == v1::FRAME_SENSOR) {
    scan->frame = ScanFrame::kSensor;
  } else if (proto.frame() == v1::FRAME_WORLD) {
    scan->frame = ScanFrame::kWorld;
  } else {
    return Status::InvalidArgument("frame must be FRAME_SENSOR or FRAME_WORLD");
  }
  if (proto.has_sensor_pose()) {
    VANTAGE_RETURN_IF_ERROR(FromProto(proto.sensor_pose(), "sensor_pose", &scan->sensor_pose));
  } else if (proto.has_robot_pose()) {
    Pose body;
    VANTAGE_RETURN_IF_ERROR(FromProto(proto.robot_pose(), "robot_pose", &body));
    scan->sensor_pose = body * sensor_mount;
  } else {
    return Status::InvalidArgument("one of sensor_pose or robot_pose is required");
  }
  if (proto.has_max_range()) {
    if (std::isnan(proto.max_range())) return Status::InvalidArgument("max_range must not be NaN");
    scan->max_range = proto.max_range();
  }
  StatusOr<std::optional<IntegrationRegion>> region =
      FromProto(proto.integration_region(), "integration_region");
  if (!region.ok()) return region.status();
  scan->region = *region;
  // A scan holds points, misses or both; together they count against the limit.
  if (proto.points().empty() && proto.miss_directions().empty()) {
    return Status::InvalidArgument("points and miss_directions are both empty");
  }
  if (!proto.points().empty()) {
    VANTAGE_RETURN_IF_ERROR(PointsFromBytes(proto.points(), "points", max_points, &scan->points));
  }
  if (!proto.miss_directions().empty()) {
    VANTAGE_RETURN_IF_ERROR(PointsFromBytes(proto.miss_directions(), "miss_directions",
                                            max_points - scan->points.size(), &scan->misses));
  }
  return Status::Ok();
}

void ToProto(const Scan& scan, v1::IntegrateScanRequest* proto) {
  proto->set_points(PointsToBytes(scan.points));
  if (!scan.misses.empty()) proto->set_miss_directions(PointsToBytes(scan.misses));
  if (scan.region) proto->set_integration_region(ToProto(*scan.region));
  proto->set_frame(scan.frame == ScanFrame::kSensor ? v1::FRAME_SENSOR : v1::FRAME_WORLD);
  ToProto(scan.sensor_pose, proto->mutable_sensor_pose());
  if (scan.max_range) proto->set_max_range(*scan.max_range);
}

namespace {

// The warning codes both ways.
constexpr std::pair<ScanWarningCode, v1::ScanWarningCode> kWarningCodes[] = {
    {ScanWarningCode::kNoWorkspaceVoxel, v1::SCAN_WARNING_CODE_NO_WORKSPACE_VOXEL},
    {ScanWarningCode::kEveryPointBeyondRange, v1::SCAN_WARNING_CODE_EVERY_POINT_BEYOND_RANGE},
    {ScanWarningCode::kBodyFrame, v1::SCAN_WARNING_CODE_BODY_FRAME},
    {ScanWarningCode::kWorldFrameLooksLikeSensorFrame,
     v1::SCAN_WARNING_CODE_WORLD_FRAME_LOOKS_LIKE_SENSOR_FRAME},
    {ScanWarningCode::kQuaternionOrder, v1::SCAN_WARNING_CODE_QUATERNION_ORDER},
    {ScanWarningCode::kNoMisses, v1::SCAN_WARNING_CODE_NO_MISSES},
};

}  // namespace

v1::ScanWarningCode ToProto(ScanWarningCode code) {
  for (const auto& [core, wire] : kWarningCodes) {
    if (core == code) return wire;
  }
  return v1::SCAN_WARNING_CODE_UNSPECIFIED;
}

std::optional<ScanWarningCode> FromProto(v1::ScanWarningCode code) {
  for (const auto& [core, wire] : kWarningCodes) {
    if (wire == code) return core;
  }
  return std::nullopt;
}

void ToProto(const IntegrationStats& stats, v1::IntegrateScanResponse* proto) {
  proto->set_points(stats.points);
  proto->set_points_beyond_range(stats.points_beyond_range);
  proto->set_misses(stats.misses);
  proto->set_clipped(stats.clipped);
  proto->set_points_in_workspace(stats.points_in_workspace);
  proto->set_rays_in_workspace(stats.rays_in_workspace);
  for (const ScanWarning& warning : stats.warnings) {
    v1::ScanWarning* added = proto->add_warnings();
    added->set_code(ToProto(warning.code));
    added->set_message(warning.message);
  }
}

void FromProto(const v1::IntegrateScanResponse& proto, IntegrationStats* stats) {
  *stats = IntegrationStats{};
  stats->points = proto.points();
  stats->points_beyond_range = proto.points_beyond_range();
  stats->misses = proto.misses();
  stats->clipped = proto.clipped();
  stats->points_in_workspace = proto.points_in_workspace();
  stats->rays_in_workspace = proto.rays_in_workspace();
  for (const v1::ScanWarning& warning : proto.warnings()) {
    // Only the codes this build knows (a newer server may send more).
    if (const std::optional<ScanWarningCode> code = FromProto(warning.code())) {
      stats->warnings.push_back({*code, warning.message()});
    }
  }
}

StatusOr<std::optional<IntegrationRegion>> FromProto(v1::IntegrationRegion region,
                                                     const std::string& field) {
  switch (region) {
    case v1::INTEGRATION_REGION_UNSPECIFIED:
      return std::optional<IntegrationRegion>();
    case v1::INTEGRATION_REGION_WORKSPACE:
      return std::optional<IntegrationRegion>(IntegrationRegion::kWorkspace);
    case v1::INTEGRATION_REGION_EVERYWHERE:
      return std::optional<IntegrationRegion>(IntegrationRegion::kEverywhere);
    default:
      return Status::InvalidArgument(field + " " + std::to_string(int(region)) + " is not known");
  }
}

v1::IntegrationRegion ToProto(IntegrationRegion region) {
  return region == IntegrationRegion::kWorkspace ? v1::INTEGRATION_REGION_WORKSPACE
                                                 : v1::INTEGRATION_REGION_EVERYWHERE;
}

StatusOr<std::optional<SurfaceUpdate>> FromProto(v1::SurfaceUpdate update,
                                                 const std::string& field) {
  switch (update) {
    case v1::SURFACE_UPDATE_UNSPECIFIED:
      return std::optional<SurfaceUpdate>();
    case v1::SURFACE_UPDATE_KEEP:
      return std::optional<SurfaceUpdate>(SurfaceUpdate::kKeep);
    case v1::SURFACE_UPDATE_OCTOMAP:
      return std::optional<SurfaceUpdate>(SurfaceUpdate::kOctomap);
    default:
      return Status::InvalidArgument(field + " " + std::to_string(int(update)) + " is not known");
  }
}

v1::SurfaceUpdate ToProto(SurfaceUpdate update) {
  return update == SurfaceUpdate::kKeep ? v1::SURFACE_UPDATE_KEEP : v1::SURFACE_UPDATE_OCTOMAP;
}

}  // namespace vantage::wire
