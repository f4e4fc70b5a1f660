#include "conversions.h"

#include <bit>
#include <cmath>
#include <cstring>

namespace vantage::server {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the point layout on the wire is little-endian; add byte swapping for this host");

void ToProto(const Box& box, v1::Box* proto) {
  server::ToProto(box.min, proto->mutable_min());
  server::ToProto(box.max, proto->mutable_max());
}

Status FromProto(const v1::Box& proto, const std::string& field, Box* box) {
  VANTAGE_RETURN_IF_ERROR(server::FromProto(proto.min(), field + ".min", &box->min));
  VANTAGE_RETURN_IF_ERROR(server::FromProto(proto.max(), field + ".max", &box->max));
  return ValidateBox(*box, field);
}

template <typename Info>
void MethodToProto(const Info& info, v1::MethodInfo* proto) {
  proto->set_name(info.name);
  proto->set_description(info.description);
  for (const ParamSpec& spec : info.params) {
    v1::ParameterInfo* parameter = proto->add_parameters();
    parameter->set_name(spec.name);
    switch (spec.type) {
      case ParamType::kInt:
        parameter->set_type(v1::PARAMETER_TYPE_INT);
        break;
      case ParamType::kDouble:
        parameter->set_type(v1::PARAMETER_TYPE_DOUBLE);
        break;
      case ParamType::kBool:
        parameter->set_type(v1::PARAMETER_TYPE_BOOL);
        break;
      case ParamType::kChoice:
        parameter->set_type(v1::PARAMETER_TYPE_CHOICE);
        break;
    }
    parameter->set_default_value(spec.default_value);
    parameter->set_min(spec.min);
    parameter->set_max(spec.max);
    for (const std::string& choice : spec.choices) parameter->add_choices(choice);
    parameter->set_description(spec.description);
  }
}

}  // namespace

Status FromProto(const v1::Vec3& proto, const std::string& field, Vec3* value) {
  *value = Vec3(proto.x(), proto.y(), proto.z());
  return ValidateFinite(*value, field);
}

Status FromProto(const v1::Pose& proto, const std::string& field, Pose* pose) {
  Vec3 position;
  VANTAGE_RETURN_IF_ERROR(FromProto(proto.position(), field + ".position", &position));
  const v1::Quaternion& q = proto.orientation();
  const Eigen::Vector4d coefficients(q.w(), q.x(), q.y(), q.z());
  if (!coefficients.allFinite()) {
    return Status::InvalidArgument(field + ".orientation must be finite");
  }
  const double norm = coefficients.norm();
  if (std::abs(norm - 1.0) > 1e-3) {
    return Status::InvalidArgument(field + ".orientation must be a unit quaternion, its norm is " +
                                   std::to_string(norm));
  }
  *pose = MakePose(position, Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()));
  return Status::Ok();
}

void ToProto(const Vec3& value, v1::Vec3* proto) {
  proto->set_x(value.x());
  proto->set_y(value.y());
  proto->set_z(value.z());
}

void ToProto(const Pose& pose, v1::Pose* proto) {
  ToProto(Vec3(pose.translation()), proto->mutable_position());
  Eigen::Quaterniond q(pose.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  v1::Quaternion* orientation = proto->mutable_orientation();
  orientation->set_w(q.w());
  orientation->set_x(q.x());
  orientation->set_y(q.y());
  orientation->set_z(q.z());
}

Status FromProto(const v1::SessionConfig& proto, SessionSettings* settings) {
  *settings = SessionSettings{};
  const v1::ModelConfig& model = proto.model();
  PartialModelConfig& m = settings->model;
  if (model.has_resolution()) m.resolution = model.resolution();
  if (model.has_workspace()) {
    VANTAGE_RETURN_IF_ERROR(FromProto(model.workspace(), "model.workspace", &m.workspace));
  }
  if (model.has_prob_hit()) m.prob_hit = model.prob_hit();
  if (model.has_prob_miss()) m.prob_miss = model.prob_miss();
  if (model.has_clamp_min()) m.clamp_min = model.clamp_min();
  if (model.has_clamp_max()) m.clamp_max = model.clamp_max();
  if (model.has_unknown_min()) m.band.unknown_min = model.unknown_min();
  if (model.has_unknown_max()) m.band.unknown_max = model.unknown_max();

  const v1::SensorConfig& sensor = proto.sensor();
  SensorConfig& s = settings->sensor;
  if (sensor.has_width()) s.width = sensor.width();
  if (sensor.has_height()) s.height = sensor.height();
  if (sensor.has_horizontal_fov_deg()) s.horizontal_fov_deg = sensor.horizontal_fov_deg();
  if (sensor.has_vertical_fov_deg()) s.vertical_fov_deg = sensor.vertical_fov_deg();
  if (sensor.has_min_depth()) s.min_depth = sensor.min_depth();
  if (sensor.has_max_depth()) s.max_depth = sensor.max_depth();

  const v1::RobotConfig& robot = proto.robot();
  FreeFlyerConfig& r = settings->robot;
  if (robot.has_position_limits()) {
    VANTAGE_RETURN_IF_ERROR(
        FromProto(robot.position_limits(), "robot.position_limits", &r.position_limits));
  }
  if (robot.has_sensor_mount()) {
    VANTAGE_RETURN_IF_ERROR(FromProto(robot.sensor_mount(), "robot.sensor_mount", &r.sensor_mount));
  }
  if (robot.has_rotation_weight()) r.rotation_weight = robot.rotation_weight();
  return ValidateSessionSettings(*settings);
}

void ToProto(const SessionSettings& settings, v1::SessionConfig* proto) {
  v1::ModelConfig* model = proto->mutable_model();
  const PartialModelConfig& m = settings.model;
  model->set_resolution(m.resolution);
  ToProto(m.workspace, model->mutable_workspace());
  model->set_prob_hit(m.prob_hit);
  model->set_prob_miss(m.prob_miss);
  model->set_clamp_min(m.clamp_min);
  model->set_clamp_max(m.clamp_max);
  model->set_unknown_min(m.band.unknown_min);
  model->set_unknown_max(m.band.unknown_max);

  v1::SensorConfig* sensor = proto->mutable_sensor();
  const SensorConfig& s = settings.sensor;
  sensor->set_width(s.width);
  sensor->set_height(s.height);
  sensor->set_horizontal_fov_deg(s.horizontal_fov_deg);
  sensor->set_vertical_fov_deg(s.vertical_fov_deg);
  sensor->set_min_depth(s.min_depth);
  sensor->set_max_depth(s.max_depth);

  v1::RobotConfig* robot = proto->mutable_robot();
  ToProto(settings.robot.position_limits, robot->mutable_position_limits());
  ToProto(settings.robot.sensor_mount, robot->mutable_sensor_mount());
  robot->set_rotation_weight(settings.robot.rotation_weight);
}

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
                                     " points; the limit is " + std::to_string(max_points));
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

void ToProto(const ModelStats& stats, v1::ModelStats* proto) {
  proto->set_occupied(stats.occupied);
  proto->set_free(stats.free);
  proto->set_unknown(stats.unknown);
  proto->set_visible_unknown(stats.visible_unknown);
  proto->set_frontier_unknown(stats.frontier_unknown);
  proto->set_workspace_voxels(stats.workspace_voxels);
  proto->set_tree_nodes(stats.tree_nodes);
  proto->set_memory_bytes(stats.memory_bytes);
  proto->set_scans(stats.scans);
}

void ToProto(const Session& session, v1::Session* proto) {
  proto->set_session_id(session.id);
  ToProto(session.settings, proto->mutable_config());
  ToProto(session.model.Stats(), proto->mutable_stats());
  proto->set_created_unix_ms(session.created_ms);
  proto->set_last_used_unix_ms(session.last_used_ms.load());
}

StatusOr<EngineKind> FromProto(v1::Engine engine, EngineKind default_engine) {
  switch (engine) {
    case v1::ENGINE_UNSPECIFIED:
      return default_engine;
    case v1::ENGINE_REFERENCE:
      return EngineKind::kReference;
    case v1::ENGINE_FAST:
      return EngineKind::kFast;
    default:
      return Status::InvalidArgument("engine " + std::to_string(int(engine)) + " is not known");
  }
}

StatusOr<ModelFormat> FromProto(v1::ModelFormat format) {
  switch (format) {
    case v1::MODEL_FORMAT_UNSPECIFIED:
    case v1::MODEL_FORMAT_BT:
      return ModelFormat::kBinary;
    case v1::MODEL_FORMAT_OT:
      return ModelFormat::kFull;
    default:
      return Status::InvalidArgument("format " + std::to_string(int(format)) + " is not known");
  }
}

Status FromProto(const v1::PlanViewsRequest& proto, EngineKind default_engine,
                 PlanRequest* request) {
  *request = PlanRequest{};
  if (!proto.synthesis().name().empty()) request->synthesis = proto.synthesis().name();
  request->synthesis_params =
      ParamMap(proto.synthesis().params().begin(), proto.synthesis().params().end());
  if (!proto.metric().name().empty()) request->metric = proto.metric().name();
  request->metric_params = ParamMap(proto.metric().params().begin(), proto.metric().params().end());
  if (proto.has_top_k()) request->top_k = proto.top_k();
  StatusOr<EngineKind> engine = FromProto(proto.engine(), default_engine);
  if (!engine.ok()) return engine.status();
  request->engine = *engine;
  if (proto.has_current_robot_pose()) {
    Pose body;
    VANTAGE_RETURN_IF_ERROR(FromProto(proto.current_robot_pose(), "current_robot_pose", &body));
    request->current_state = FreeFlyer::StateOfBodyPose(body);
  }
  request->motion_cost_weight = proto.motion_cost_weight();
  request->min_overlap = proto.min_overlap();
  const v1::StopCriteria& stop = proto.stop_criteria();
  if (!(stop.min_information() >= 0) || !(stop.min_relative_information() >= 0)) {
    return Status::InvalidArgument("stop_criteria thresholds must be >= 0");
  }
  return Status::Ok();
}

void ToProto(const ScoredView& view, bool feasible, v1::ScoredView* proto) {
  ToProto(view.view.sensor_pose, proto->mutable_sensor_pose());
  if (view.view.state.size() == 7) {
    ToProto(FreeFlyer::BodyPose(view.view.state), proto->mutable_robot_pose());
  }
  proto->set_score(view.score);
  proto->set_utility(view.utility);
  proto->set_motion_cost(view.motion_cost);
  proto->set_overlap_rejected(view.overlap_rejected);
  proto->set_candidate_index(view.candidate_index);
  proto->set_feasible(feasible);
  v1::ViewStats* stats = proto->mutable_stats();
  stats->set_occupied(view.stats.occupied);
  stats->set_free(view.stats.free);
  stats->set_unknown(view.stats.unknown);
  stats->set_rays(view.stats.rays);
  stats->set_rays_hit_occupied(view.stats.rays_hit_occupied);
  stats->set_voxel_visits(view.stats.voxel_visits);
}

void ToProto(const PlanTimings& timings, v1::PlanTimings* proto) {
  proto->set_snapshot_ms(timings.snapshot_ms);
  proto->set_synthesis_ms(timings.synthesis_ms);
  proto->set_evaluation_ms(timings.evaluation_ms);
  proto->set_total_ms(timings.total_ms);
}

void ToProto(const MetricInfo& info, v1::MethodInfo* proto) { MethodToProto(info, proto); }
void ToProto(const SynthesisInfo& info, v1::MethodInfo* proto) { MethodToProto(info, proto); }

v1::StopReason ToProto(StopReason reason) {
  switch (reason) {
    case StopReason::kNone:
      return v1::STOP_REASON_NONE;
    case StopReason::kIterationBudget:
      return v1::STOP_REASON_MAX_SCANS;
    case StopReason::kLowInformation:
      return v1::STOP_REASON_LOW_INFORMATION;
    case StopReason::kNoFeasibleCandidate:
      return v1::STOP_REASON_NO_FEASIBLE_CANDIDATE;
  }
  return v1::STOP_REASON_UNSPECIFIED;
}

v1::VoxelClass ToProto(VoxelClass voxel_class) {
  switch (voxel_class) {
    case VoxelClass::kFree:
      return v1::VOXEL_CLASS_FREE;
    case VoxelClass::kUnknown:
      return v1::VOXEL_CLASS_UNKNOWN;
    case VoxelClass::kOccupied:
      return v1::VOXEL_CLASS_OCCUPIED;
  }
  return v1::VOXEL_CLASS_UNSPECIFIED;
}

}  // namespace vantage::server
