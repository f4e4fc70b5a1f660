// Proto <-> core conversion, all of it. Conversions from the wire validate and name the field.
#pragma once

#include <string>
#include <vector>

#include "session_store.h"
#include "vantage/planner.h"
#include "vantage/reconstructor.h"
#include "vantage/registry.h"
#include "vantage/v1/planner.pb.h"

namespace vantage::server {

namespace v1 = ::vantage::v1;

// Unset fields take the core defaults; the result is validated.
Status FromProto(const v1::SessionConfig& proto, SessionSettings* settings);
void ToProto(const SessionSettings& settings, v1::SessionConfig* proto);

Status FromProto(const v1::Vec3& proto, const std::string& field, Vec3* value);
// Position finite, orientation a unit quaternion (norm within 1e-3 of 1).
Status FromProto(const v1::Pose& proto, const std::string& field, Pose* pose);
void ToProto(const Vec3& value, v1::Vec3* proto);
void ToProto(const Pose& pose, v1::Pose* proto);

// Packed little-endian float32 xyz: the length must be a positive multiple of 12 and hold at
// most max_points points (resource_exhausted beyond).
Status PointsFromBytes(const std::string& bytes, const std::string& field, std::size_t max_points,
                       std::vector<Vec3>* points);
// The inverse, for clients and tests.
std::string PointsToBytes(const std::vector<Vec3>& points);

void ToProto(const ModelStats& stats, v1::ModelStats* proto);
// The caller holds the session's model lock (shared).
void ToProto(const Session& session, v1::Session* proto);

StatusOr<EngineKind> FromProto(v1::Engine engine, EngineKind default_engine);
StatusOr<ModelFormat> FromProto(v1::ModelFormat format);

// The planner request of a PlanViews call.
Status FromProto(const v1::PlanViewsRequest& proto, EngineKind default_engine,
                 PlanRequest* request);
void ToProto(const ScoredView& view, bool feasible, v1::ScoredView* proto);
void ToProto(const PlanTimings& timings, v1::PlanTimings* proto);

void ToProto(const MetricInfo& info, v1::MethodInfo* proto);
void ToProto(const SynthesisInfo& info, v1::MethodInfo* proto);

v1::VoxelClass ToProto(VoxelClass voxel_class);
// kIterationBudget is the service's max_scans.
v1::StopReason ToProto(StopReason reason);

}  // namespace vantage::server
