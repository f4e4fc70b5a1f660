// Proto <-> core conversion, all of it, both ways: the server converts requests from the wire and
// answers to it, clients the other way round. Conversions from the wire validate and name the
// proto's field.
#pragma once

#include <string>
#include <vector>

#include "vantage/planner.h"
#include "vantage/registry.h"
#include "vantage/session.h"
#include "vantage/v1/planner.pb.h"
#include "vantage/voxel_query.h"

namespace vantage::wire {

namespace v1 = ::vantage::v1;

// Geometry. A pose's orientation must be a unit quaternion (norm within 1e-3 of 1).
Status FromProto(const v1::Vec3& proto, const std::string& field, Vec3* value);
Status FromProto(const v1::Pose& proto, const std::string& field, Pose* pose);
Status FromProto(const v1::Box& proto, const std::string& field, Box* box);
void ToProto(const Vec3& value, v1::Vec3* proto);
void ToProto(const Pose& pose, v1::Pose* proto);
void ToProto(const Box& box, v1::Box* proto);

// Unset fields take the core defaults; the result is validated.
Status FromProto(const v1::SessionConfig& proto, SessionConfig* config);
void ToProto(const SessionConfig& config, v1::SessionConfig* proto);
// The robot's part (robot_conversions.cc): the free flyer's fields and the chosen kind's.
Status FromProto(const v1::RobotConfig& proto, RobotConfig* config);
void ToProto(const RobotConfig& config, v1::RobotConfig* proto);
void ToProto(const RobotKindInfo& info, v1::RobotKindInfo* proto);

// Navigation and paths (navigation_conversions.cc). Unset fields take the core defaults.
Status FromProto(const v1::NavigationConfig& proto, NavigationConfig* config);
void ToProto(const NavigationConfig& config, v1::NavigationConfig* proto);
// UNSPECIFIED is empty (the session's choice); unknown values name `field`.
StatusOr<std::optional<UnknownSpace>> FromProto(v1::UnknownSpace unknown, const std::string& field);
v1::UnknownSpace ToProto(UnknownSpace unknown);
StatusOr<PathPlanner> FromProto(v1::PathPlanner planner, const std::string& field);
v1::PathPlanner ToProto(PathPlanner planner);
v1::Reachability ToProto(Reachability reachability);
Reachability FromProto(v1::Reachability reachability);
void ToProto(const Path& path, v1::Path* proto);
Status FromProto(const v1::Path& proto, const std::string& field, Path* path);
// A PlanPath call: its start (a body pose or a robot state) and its goal (one of three).
struct PathQuery {
  std::optional<Pose> start;
  std::optional<RobotState> start_state;
  std::optional<Pose> goal_body;
  std::optional<Pose> goal_sensor;
  std::optional<RobotState> goal_state;
  std::optional<UnknownSpace> unknown;
  PathPlanner planner = PathPlanner::kRrtConnect;
};
Status FromProto(const v1::PlanPathRequest& proto, PathQuery* query);

// Packed little-endian float32 xyz: the length must be a positive multiple of 12 and hold at
// most max_points points (resource_exhausted beyond).
Status PointsFromBytes(const std::string& bytes, const std::string& field, std::size_t max_points,
                       std::vector<Vec3>* points);
std::string PointsToBytes(const std::vector<Vec3>& points);

// A scan of a session whose robot carries the sensor at `sensor_mount` (a robot_pose becomes the
// sensor pose robot_pose * sensor_mount); at most max_points points.
Status FromProto(const v1::IntegrateScanRequest& proto, const Pose& sensor_mount,
                 std::size_t max_points, Scan* scan);
// The request for a scan (the session id is the caller's to set).
void ToProto(const Scan& scan, v1::IntegrateScanRequest* proto);
// Scan warning codes; a code this build does not know is empty.
v1::ScanWarningCode ToProto(ScanWarningCode code);
std::optional<ScanWarningCode> FromProto(v1::ScanWarningCode code);
void ToProto(const IntegrationStats& stats, v1::IntegrateScanResponse* proto);
// UNSPECIFIED is empty (the session's or the server's choice); unknown values name `field`.
StatusOr<std::optional<IntegrationRegion>> FromProto(v1::IntegrationRegion region,
                                                     const std::string& field);
v1::IntegrationRegion ToProto(IntegrationRegion region);
// UNSPECIFIED is empty (the default, KEEP); unknown values name `field`.
StatusOr<std::optional<SurfaceUpdate>> FromProto(v1::SurfaceUpdate update,
                                                 const std::string& field);
v1::SurfaceUpdate ToProto(SurfaceUpdate update);
void FromProto(const v1::IntegrateScanResponse& proto, IntegrationStats* stats);

// A session's description (times in milliseconds since the Unix epoch).
void ToProto(const std::string& session_id, const SessionConfig& config, const ModelStats& stats,
             std::int64_t created_unix_ms, std::int64_t last_used_unix_ms, v1::Session* proto);

void ToProto(const ModelStats& stats, v1::ModelStats* proto);
void FromProto(const v1::ModelStats& proto, ModelStats* stats);

StatusOr<EngineKind> FromProto(v1::Engine engine, EngineKind default_engine);
v1::Engine ToProto(EngineKind engine);
StatusOr<ModelFormat> FromProto(v1::ModelFormat format);

// A PlanViews call: the planner request and the stop criteria.
Status FromProto(const v1::PlanViewsRequest& proto, EngineKind default_engine, PlanRequest* request,
                 StopCriteria* criteria);
void ToProto(const PlanRequest& request, const StopCriteria& criteria, v1::PlanViewsRequest* proto);
// Its answer.
// Views carry their robot states; a free flyer's also its body pose (robot_pose).
void ToProto(const PlannedViews& planned, RobotKind robot, v1::PlanViewsResponse* proto);
Status FromProto(const v1::PlanViewsResponse& proto, PlannedViews* planned);

void ToProto(const ScoredView& view, bool feasible, RobotKind robot, v1::ScoredView* proto);
// The view's robot state is the free flyer's state of its robot pose.
Status FromProto(const v1::ScoredView& proto, const std::string& field, ScoredView* view);
void ToProto(const PlanTimings& timings, v1::PlanTimings* proto);
void FromProto(const v1::PlanTimings& proto, PlanTimings* timings);

void ToProto(const MetricInfo& info, v1::MethodInfo* proto);
void ToProto(const SynthesisInfo& info, v1::MethodInfo* proto);

// A GetVoxels call's query; classes outside the enum are invalid_argument.
Status FromProto(const v1::GetVoxelsRequest& proto, VoxelQuery* query);
v1::VoxelClass ToProto(VoxelClass voxel_class);
StatusOr<VoxelClass> FromProto(v1::VoxelClass voxel_class);
// Records into a batch (appended to its arrays).
void ToProto(const std::vector<VoxelRecord>& voxels, double resolution, v1::VoxelBatch* proto);

v1::StopReason ToProto(StopReason reason);
StopReason FromProto(v1::StopReason reason);

}  // namespace vantage::wire
