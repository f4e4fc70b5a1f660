#include "vantage/session.h"

namespace vantage {

namespace {

Status ValidateNavigation(const SessionConfig& config) {
  if (!config.navigation.enabled) return Status::Ok();
  if (config.robot.kind != RobotKind::kFreeFlyer) {
    return Status::InvalidArgument(std::string("navigation is for robots that fly (free_flyer); "
                                               "this session's robot is ") +
                                   RobotKindName(config.robot.kind));
  }
  VANTAGE_RETURN_IF_ERROR(ValidateNavigationConfig(config.navigation, config.model.resolution,
                                                   config.robot.position_limits));
  const Status map = ValidateModelConfig(
      NavigationModelConfig(config.navigation, config.model, config.robot.position_limits));
  if (!map.ok()) return Status(map.code(), "navigation: " + map.message());
  return Status::Ok();
}

}  // namespace

Status ValidateSessionConfig(const SessionConfig& config) {
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(config.model));
  VANTAGE_RETURN_IF_ERROR(ValidateSensorConfig(config.sensor));
  VANTAGE_RETURN_IF_ERROR(MakeRobot(config.robot).status());
  return ValidateNavigation(config);
}

StatusOr<PlanningSession> PlanningSession::Create(const SessionConfig& config) {
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(config.model));
  StatusOr<PartialModel> model = PartialModel::Create(config.model);
  if (!model.ok()) return model.status();
  return Restore(config, std::move(*model), {});
}

PlanningSession::PlanningSession(SessionConfig config, PartialModel model,
                                 std::optional<PartialModel> navigation,
                                 std::shared_ptr<const Robot> robot)
    : config_(std::move(config)),
      model_(std::move(model)),
      navigation_(std::move(navigation)),
      sensor_(config_.sensor),
      robot_(std::move(robot)) {}

StatusOr<PlanningSession> PlanningSession::Restore(SessionConfig config, PartialModel model,
                                                   std::map<std::string, double> first_best_scores,
                                                   std::optional<PartialModel> navigation) {
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(config.model));
  VANTAGE_RETURN_IF_ERROR(ValidateSensorConfig(config.sensor));
  StatusOr<std::shared_ptr<const Robot>> robot = MakeRobot(config.robot);
  if (!robot.ok()) return robot.status();
  VANTAGE_RETURN_IF_ERROR(ValidateNavigation(config));
  if (model.resolution() != config.model.resolution) {
    return Status::InvalidArgument("the model's resolution differs from model.resolution");
  }
  if (!config.navigation.enabled) {
    navigation.reset();
  } else if (!navigation) {
    StatusOr<PartialModel> created = PartialModel::Create(
        NavigationModelConfig(config.navigation, config.model, config.robot.position_limits));
    if (!created.ok()) return created.status();
    navigation = std::move(*created);
  }
  PlanningSession session(std::move(config), std::move(model), std::move(navigation),
                          std::move(*robot));
  session.stop_tracker_ = StopTracker(std::move(first_best_scores));
  return session;
}

std::size_t PlanningSession::MemoryBytes() const {
  return model_.MemoryBytes() + (navigation_ ? navigation_->MemoryBytes() : 0);
}

StatusOr<PreparedScan> PlanningSession::Prepare(const Scan& scan) const {
  if (!scan.sensor_pose.matrix().allFinite()) {
    return Status::InvalidArgument("sensor_pose must be finite");
  }
  PreparedScan prepared;
  prepared.max_range = scan.max_range.value_or(config_.sensor.max_depth);
  prepared.region = scan.region;
  prepared.origin = scan.sensor_pose.translation();
  if (scan.frame == ScanFrame::kWorld) {
    prepared.points = scan.points;
    prepared.misses = scan.misses;
  } else {
    prepared.points.resize(scan.points.size());
    prepared.misses.resize(scan.misses.size());
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      prepared.points[i] = scan.sensor_pose * scan.points[i];
    }
    for (std::size_t i = 0; i < scan.misses.size(); ++i) {
      prepared.misses[i] = scan.sensor_pose.linear() * scan.misses[i];
    }
  }
  VANTAGE_RETURN_IF_ERROR(
      model_.ValidateScan(prepared.points, prepared.misses, prepared.origin, prepared.max_range));
  if (navigation_) {
    VANTAGE_RETURN_IF_ERROR(navigation_->ValidateScan(prepared.points, prepared.misses,
                                                      prepared.origin, prepared.max_range));
  }
  return prepared;
}

StatusOr<IntegrationStats> PlanningSession::Integrate(const PreparedScan& scan,
                                                      const IntegrationOptions& options) {
  IntegrationOptions scan_options = options;
  if (scan.region) scan_options.region = scan.region;
  StatusOr<IntegrationStats> stats =
      model_.Integrate(scan.points, scan.misses, scan.origin, scan.max_range, scan_options);
  if (!stats.ok() || !navigation_) return stats;
  // The same rays into the navigation map, clipped to its box (it checked the same scan).
  IntegrationOptions navigation_options = options;
  navigation_options.region = IntegrationRegion::kWorkspace;
  StatusOr<IntegrationStats> moved = navigation_->Integrate(scan.points, scan.misses, scan.origin,
                                                            scan.max_range, navigation_options);
  if (!moved.ok()) return moved.status();
  return stats;
}

StatusOr<IntegrationStats> PlanningSession::Integrate(const Scan& scan,
                                                      const IntegrationOptions& options) {
  StatusOr<PreparedScan> prepared = Prepare(scan);
  if (!prepared.ok()) return prepared.status();
  return Integrate(*prepared, options);
}

StatusOr<PlannedViews> PlanningSession::Plan(const Planner& planner, const PlanRequest& request,
                                             const StopCriteria& criteria,
                                             const StopCheck& stop) const {
  VANTAGE_RETURN_IF_ERROR(ValidateStopCriteria(criteria));
  PlanRequest with_map = request;
  if (navigation_) {
    with_map.navigation_map = &*navigation_;
    with_map.navigation = config_.navigation;
  }
  StatusOr<PlanResult> plan = planner.Plan(model_, sensor_, *robot_, with_map, stop);
  if (!plan.ok()) return plan.status();
  PlannedViews planned;
  planned.stop = stop_tracker_.Suggest(*plan, request.metric, model_.scans_integrated(), criteria);
  planned.plan = std::move(*plan);
  return planned;
}

}  // namespace vantage
