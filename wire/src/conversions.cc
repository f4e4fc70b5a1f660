#include "vantage/wire/conversions.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

namespace vantage::wire {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the point layout on the wire is little-endian; add byte swapping for this host");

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

void StrategyToProto(const std::string& name, const ParamMap& params, v1::Strategy* proto) {
  proto->set_name(name);
  proto->mutable_params()->insert(params.begin(), params.end());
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

Status FromProto(const v1::Box& proto, const std::string& field, Box* box) {
  VANTAGE_RETURN_IF_ERROR(FromProto(proto.min(), field + ".min", &box->min));
  VANTAGE_RETURN_IF_ERROR(FromProto(proto.max(), field + ".max", &box->max));
  return ValidateBox(*box, field);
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

void ToProto(const Box& box, v1::Box* proto) {
  ToProto(box.min, proto->mutable_min());
  ToProto(box.max, proto->mutable_max());
}

Status FromProto(const v1::SessionConfig& proto, SessionConfig* config) {
  *config = SessionConfig{};
  const v1::ModelConfig& model = proto.model();
  PartialModelConfig& m = config->model;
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
  StatusOr<std::optional<IntegrationRegion>> region =
      FromProto(model.integration_region(), "model.integration_region");
  if (!region.ok()) return region.status();
  if (*region) m.integration_region = **region;
  StatusOr<std::optional<SurfaceUpdate>> surface =
      FromProto(model.surface_update(), "model.surface_update");
  if (!surface.ok()) return surface.status();
  if (*surface) m.surface_update = **surface;

  const v1::SensorConfig& sensor = proto.sensor();
  SensorConfig& s = config->sensor;
  if (sensor.has_width()) s.width = sensor.width();
  if (sensor.has_height()) s.height = sensor.height();
  if (sensor.has_horizontal_fov_deg()) s.horizontal_fov_deg = sensor.horizontal_fov_deg();
  if (sensor.has_vertical_fov_deg()) s.vertical_fov_deg = sensor.vertical_fov_deg();
  if (sensor.has_min_depth()) s.min_depth = sensor.min_depth();
  if (sensor.has_max_depth()) s.max_depth = sensor.max_depth();

  VANTAGE_RETURN_IF_ERROR(FromProto(proto.robot(), &config->robot));
  VANTAGE_RETURN_IF_ERROR(FromProto(proto.navigation(), &config->navigation));
  // A drone's stand-off and paths are its navigation map's: on unless the client set it up.
  if (config->robot.kind == RobotKind::kDrone && !proto.has_navigation()) {
    config->navigation.enabled = true;
  }
  return ValidateSessionConfig(*config);
}

void ToProto(const SessionConfig& config, v1::SessionConfig* proto) {
  v1::ModelConfig* model = proto->mutable_model();
  const PartialModelConfig& m = config.model;
  model->set_resolution(m.resolution);
  ToProto(m.workspace, model->mutable_workspace());
  model->set_prob_hit(m.prob_hit);
  model->set_prob_miss(m.prob_miss);
  model->set_clamp_min(m.clamp_min);
  model->set_clamp_max(m.clamp_max);
  model->set_unknown_min(m.band.unknown_min);
  model->set_unknown_max(m.band.unknown_max);
  model->set_integration_region(ToProto(m.integration_region));
  model->set_surface_update(ToProto(m.surface_update));

  v1::SensorConfig* sensor = proto->mutable_sensor();
  const SensorConfig& s = config.sensor;
  sensor->set_width(s.width);
  sensor->set_height(s.height);
  sensor->set_horizontal_fov_deg(s.horizontal_fov_deg);
  sensor->set_vertical_fov_deg(s.vertical_fov_deg);
  sensor->set_min_depth(s.min_depth);
  sensor->set_max_depth(s.max_depth);

  ToProto(config.robot, proto->mutable_robot());
  if (config.navigation.enabled) ToProto(config.navigation, proto->mutable_navigation());
}

void ToProto(const std::string& session_id, const SessionConfig& config, const ModelStats& stats,
             std::int64_t created_unix_ms, std::int64_t last_used_unix_ms, v1::Session* proto) {
  proto->set_session_id(session_id);
  ToProto(config, proto->mutable_config());
  ToProto(stats, proto->mutable_stats());
  proto->set_created_unix_ms(created_unix_ms);
  proto->set_last_used_unix_ms(last_used_unix_ms);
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

void FromProto(const v1::ModelStats& proto, ModelStats* stats) {
  *stats = ModelStats{};
  stats->occupied = proto.occupied();
  stats->free = proto.free();
  stats->unknown = proto.unknown();
  stats->visible_unknown = proto.visible_unknown();
  stats->frontier_unknown = proto.frontier_unknown();
  stats->workspace_voxels = proto.workspace_voxels();
  stats->tree_nodes = proto.tree_nodes();
  stats->memory_bytes = proto.memory_bytes();
  stats->scans = proto.scans();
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

v1::Engine ToProto(EngineKind engine) {
  return engine == EngineKind::kFast ? v1::ENGINE_FAST : v1::ENGINE_REFERENCE;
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

Status FromProto(const v1::PlanViewsRequest& proto, EngineKind default_engine, PlanRequest* request,
                 StopCriteria* criteria) {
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
  if (proto.has_current_robot_pose() && proto.current_robot_state_size() > 0) {
    return Status::InvalidArgument(
        "current_robot_pose and current_robot_state: give one (the pose is a free flyer's)");
  }
  if (proto.has_current_robot_pose()) {
    Pose body;
    VANTAGE_RETURN_IF_ERROR(FromProto(proto.current_robot_pose(), "current_robot_pose", &body));
    request->current_state = FreeFlyer::StateOfBodyPose(body);
  } else if (proto.current_robot_state_size() > 0) {
    request->current_state =
        RobotState(proto.current_robot_state().begin(), proto.current_robot_state().end());
  }
  request->motion_cost_weight = proto.motion_cost_weight();
  request->min_overlap = proto.min_overlap();
  switch (proto.selection()) {
    case v1::SELECTION_UNSPECIFIED:
    case v1::SELECTION_INDEPENDENT:
      request->selection = Selection::kIndependent;
      break;
    case v1::SELECTION_GREEDY_SET:
      request->selection = Selection::kGreedySet;
      break;
    case v1::SELECTION_SET_COVER:
      request->selection = Selection::kSetCover;
      break;
    default:
      return Status::InvalidArgument("selection " + std::to_string(int(proto.selection())) +
                                     " is not one of the Selection values");
  }
  request->paths = proto.paths();
  StatusOr<std::optional<UnknownSpace>> unknown = FromProto(proto.unknown_space(), "unknown_space");
  if (!unknown.ok()) return unknown.status();
  request->unknown_space = *unknown;
  request->include_unreachable = proto.include_unreachable();
  request->visiting_paths = proto.visiting_paths();
  if (proto.ray_stride() > std::uint32_t(kMaxRayStride)) {
    return Status::InvalidArgument("ray_stride must be in [0, " + std::to_string(kMaxRayStride) +
                                   "] (0: automatic), got " + std::to_string(proto.ray_stride()));
  }
  request->ray_stride = int(proto.ray_stride());
  if (proto.coarse_stride() > std::uint32_t(kMaxRayStride)) {
    return Status::InvalidArgument("coarse_stride must be in [0, " + std::to_string(kMaxRayStride) +
                                   "] (0: automatic), got " +
                                   std::to_string(proto.coarse_stride()));
  }
  request->coarse_stride = int(proto.coarse_stride());
  if (proto.shortlist() > 10000) {
    return Status::InvalidArgument(
        "shortlist must be in [1, 10000] (0: " + std::to_string(kDefaultShortlist) + "), got " +
        std::to_string(proto.shortlist()));
  }
  request->shortlist = proto.shortlist() == 0 ? kDefaultShortlist : int(proto.shortlist());
  StatusOr<PathPlanner> planner = FromProto(proto.path_planner(), "path_planner");
  if (!planner.ok()) return planner.status();
  request->path_planner = *planner;
  *criteria = StopCriteria{};
  const v1::StopCriteria& stop = proto.stop_criteria();
  criteria->max_scans = stop.max_scans();
  criteria->min_information = stop.min_information();
  criteria->min_relative_information = stop.min_relative_information();
  return ValidateStopCriteria(*criteria);
}

void ToProto(const PlanRequest& request, const StopCriteria& criteria,
             v1::PlanViewsRequest* proto) {
  StrategyToProto(request.synthesis, request.synthesis_params, proto->mutable_synthesis());
  StrategyToProto(request.metric, request.metric_params, proto->mutable_metric());
  proto->set_top_k(request.top_k);
  proto->set_engine(ToProto(request.engine));
  if (request.current_state) {
    for (double value : *request.current_state) proto->add_current_robot_state(value);
  }
  proto->set_motion_cost_weight(request.motion_cost_weight);
  proto->set_min_overlap(request.min_overlap);
  switch (request.selection) {
    case Selection::kGreedySet:
      proto->set_selection(v1::SELECTION_GREEDY_SET);
      break;
    case Selection::kSetCover:
      proto->set_selection(v1::SELECTION_SET_COVER);
      break;
    default:
      proto->set_selection(v1::SELECTION_INDEPENDENT);
  }
  proto->set_paths(request.paths);
  if (request.unknown_space) proto->set_unknown_space(ToProto(*request.unknown_space));
  proto->set_include_unreachable(request.include_unreachable);
  proto->set_visiting_paths(request.visiting_paths);
  proto->set_ray_stride(std::uint32_t(request.ray_stride));
  proto->set_coarse_stride(std::uint32_t(request.coarse_stride));
  proto->set_shortlist(std::uint32_t(request.shortlist));
  proto->set_path_planner(ToProto(request.path_planner));
  v1::StopCriteria* stop = proto->mutable_stop_criteria();
  stop->set_max_scans(std::uint32_t(criteria.max_scans));
  stop->set_min_information(criteria.min_information);
  stop->set_min_relative_information(criteria.min_relative_information);
}

void ToProto(const PlannedViews& planned, RobotKind robot, v1::PlanViewsResponse* proto) {
  const PlanResult& plan = planned.plan;
  for (const ScoredView& view : plan.views) ToProto(view, true, robot, proto->add_views());
  proto->set_candidates(plan.candidates);
  proto->set_feasible(plan.feasible);
  proto->set_voxel_visits(plan.voxel_visits);
  for (std::uint32_t index : plan.visiting_order) proto->add_visiting_order(index);
  proto->set_visiting_cost(plan.visiting_cost);
  for (const ScoredView& view : plan.unreachable) {
    ToProto(view, true, robot, proto->add_unreachable());
  }
  proto->set_navigation_revision(plan.navigation_revision);
  for (const Path& path : plan.visiting_paths) ToProto(path, proto->add_visiting_paths());
  proto->set_visiting_paths_error(plan.visiting_paths_error);
  proto->set_ray_stride(std::uint32_t(plan.ray_stride));
  proto->set_rays_per_view(plan.rays_per_view);
  proto->set_coarse_stride(std::uint32_t(plan.coarse_stride));
  proto->set_shortlisted(plan.shortlisted);
  ToProto(plan.timings, proto->mutable_timings());
  v1::StopSuggestion* stop = proto->mutable_stop();
  stop->set_stop(planned.stop.stop());
  stop->set_reason(ToProto(planned.stop.reason));
  stop->set_detail(planned.stop.detail);
}

Status FromProto(const v1::PlanViewsResponse& proto, PlannedViews* planned) {
  *planned = PlannedViews{};
  PlanResult& plan = planned->plan;
  for (int i = 0; i < proto.views_size(); ++i) {
    VANTAGE_RETURN_IF_ERROR(
        FromProto(proto.views(i), "views[" + std::to_string(i) + "]", &plan.views.emplace_back()));
  }
  plan.candidates = proto.candidates();
  plan.feasible = proto.feasible();
  plan.voxel_visits = proto.voxel_visits();
  for (std::uint32_t index : proto.visiting_order()) {
    if (index >= plan.views.size()) {
      return Status::InvalidArgument("visiting_order holds " + std::to_string(index) +
                                     ", past the views");
    }
    plan.visiting_order.push_back(index);
  }
  plan.visiting_cost = proto.visiting_cost();
  for (int i = 0; i < proto.unreachable_size(); ++i) {
    VANTAGE_RETURN_IF_ERROR(FromProto(proto.unreachable(i),
                                      "unreachable[" + std::to_string(i) + "]",
                                      &plan.unreachable.emplace_back()));
  }
  plan.navigation_revision = proto.navigation_revision();
  for (int i = 0; i < proto.visiting_paths_size(); ++i) {
    VANTAGE_RETURN_IF_ERROR(FromProto(proto.visiting_paths(i),
                                      "visiting_paths[" + std::to_string(i) + "]",
                                      &plan.visiting_paths.emplace_back()));
  }
  plan.visiting_paths_error = proto.visiting_paths_error();
  plan.ray_stride = int(std::min<std::uint32_t>(proto.ray_stride(), std::uint32_t(kMaxRayStride)));
  plan.rays_per_view = proto.rays_per_view();
  plan.coarse_stride =
      int(std::min<std::uint32_t>(proto.coarse_stride(), std::uint32_t(kMaxRayStride)));
  plan.shortlisted = proto.shortlisted();
  FromProto(proto.timings(), &plan.timings);
  planned->stop.reason = FromProto(proto.stop().reason());
  planned->stop.detail = proto.stop().detail();
  return Status::Ok();
}

void ToProto(const ScoredView& view, bool feasible, RobotKind robot, v1::ScoredView* proto) {
  ToProto(view.view.sensor_pose, proto->mutable_sensor_pose());
  if (robot == RobotKind::kFreeFlyer && view.view.state.size() == 7) {
    ToProto(FreeFlyer::BodyPose(view.view.state), proto->mutable_robot_pose());
  } else if (robot == RobotKind::kDrone && view.view.state.size() == 5) {
    ToProto(DroneBodyPose(view.view.state), proto->mutable_robot_pose());
  }
  for (double value : view.view.state) proto->add_robot_state(value);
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
  proto->set_reachability(ToProto(view.reachability));
  if (view.path) ToProto(*view.path, proto->mutable_path());
  proto->set_path_error(view.path_error);
}

Status FromProto(const v1::ScoredView& proto, const std::string& field, ScoredView* view) {
  *view = ScoredView{};
  VANTAGE_RETURN_IF_ERROR(
      FromProto(proto.sensor_pose(), field + ".sensor_pose", &view->view.sensor_pose));
  if (proto.robot_state_size() > 0) {
    view->view.state = RobotState(proto.robot_state().begin(), proto.robot_state().end());
  } else if (proto.has_robot_pose()) {
    Pose body;
    VANTAGE_RETURN_IF_ERROR(FromProto(proto.robot_pose(), field + ".robot_pose", &body));
    view->view.state = FreeFlyer::StateOfBodyPose(body);
  }
  view->score = proto.score();
  view->utility = proto.utility();
  view->motion_cost = proto.motion_cost();
  view->overlap_rejected = proto.overlap_rejected();
  view->candidate_index = proto.candidate_index();
  const v1::ViewStats& stats = proto.stats();
  view->stats.occupied = stats.occupied();
  view->stats.free = stats.free();
  view->stats.unknown = stats.unknown();
  view->stats.rays = stats.rays();
  view->stats.rays_hit_occupied = stats.rays_hit_occupied();
  view->stats.voxel_visits = stats.voxel_visits();
  view->reachability = FromProto(proto.reachability());
  if (proto.has_path()) {
    VANTAGE_RETURN_IF_ERROR(FromProto(proto.path(), field + ".path", &view->path.emplace()));
  }
  view->path_error = proto.path_error();
  return Status::Ok();
}

void ToProto(const PlanTimings& timings, v1::PlanTimings* proto) {
  proto->set_snapshot_ms(timings.snapshot_ms);
  proto->set_synthesis_ms(timings.synthesis_ms);
  proto->set_evaluation_ms(timings.evaluation_ms);
  proto->set_navigation_ms(timings.navigation_ms);
  proto->set_paths_ms(timings.paths_ms);
  proto->set_total_ms(timings.total_ms);
}

void FromProto(const v1::PlanTimings& proto, PlanTimings* timings) {
  timings->snapshot_ms = proto.snapshot_ms();
  timings->synthesis_ms = proto.synthesis_ms();
  timings->evaluation_ms = proto.evaluation_ms();
  timings->navigation_ms = proto.navigation_ms();
  timings->paths_ms = proto.paths_ms();
  timings->total_ms = proto.total_ms();
}

void ToProto(const MetricInfo& info, v1::MethodInfo* proto) { MethodToProto(info, proto); }
void ToProto(const SynthesisInfo& info, v1::MethodInfo* proto) { MethodToProto(info, proto); }

v1::StopReason ToProto(StopReason reason) {
  switch (reason) {
    case StopReason::kNone:
      return v1::STOP_REASON_NONE;
    case StopReason::kMaxScans:
      return v1::STOP_REASON_MAX_SCANS;
    case StopReason::kLowInformation:
      return v1::STOP_REASON_LOW_INFORMATION;
    case StopReason::kNoFeasibleCandidate:
      return v1::STOP_REASON_NO_FEASIBLE_CANDIDATE;
  }
  return v1::STOP_REASON_UNSPECIFIED;
}

StopReason FromProto(v1::StopReason reason) {
  switch (reason) {
    case v1::STOP_REASON_MAX_SCANS:
      return StopReason::kMaxScans;
    case v1::STOP_REASON_LOW_INFORMATION:
      return StopReason::kLowInformation;
    case v1::STOP_REASON_NO_FEASIBLE_CANDIDATE:
      return StopReason::kNoFeasibleCandidate;
    default:
      return StopReason::kNone;
  }
}

}  // namespace vantage::wire
