#include "vantage/session.h"

namespace vantage {

Status ValidateSessionConfig(const SessionConfig& config) {
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(config.model));
  VANTAGE_RETURN_IF_ERROR(ValidateSensorConfig(config.sensor));
  return MakeRobot(config.robot).status();
}

StatusOr<PlanningSession> PlanningSession::Create(const SessionConfig& config) {
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(config.model));
  VANTAGE_RETURN_IF_ERROR(ValidateSensorConfig(config.sensor));
  StatusOr<std::shared_ptr<const Robot>> robot = MakeRobot(config.robot);
  if (!robot.ok()) return robot.status();
  StatusOr<PartialModel> model = PartialModel::Create(config.model);
  if (!model.ok()) return model.status();
  return PlanningSession(config, std::move(*model), std::move(*robot));
}

PlanningSession::PlanningSession(SessionConfig config, PartialModel model,
                                 std::shared_ptr<const Robot> robot)
    : config_(std::move(config)),
      model_(std::move(model)),
      sensor_(config_.sensor),
      robot_(std::move(robot)) {}

StatusOr<PlanningSession> PlanningSession::Restore(
    SessionConfig config, PartialModel model, std::map<std::string, double> first_best_scores) {
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(config.model));
  VANTAGE_RETURN_IF_ERROR(ValidateSensorConfig(config.sensor));
  StatusOr<std::shared_ptr<const Robot>> robot = MakeRobot(config.robot);
  if (!robot.ok()) return robot.status();
  if (model.resolution() != config.model.resolution) {
    return Status::InvalidArgument("the model's resolution differs from model.resolution");
  }
  PlanningSession session(std::move(config), std::move(model), std::move(*robot));
  session.stop_tracker_ = StopTracker(std::move(first_best_scores));
  return session;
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
  return prepared;
}

StatusOr<IntegrationStats> PlanningSession::Integrate(const PreparedScan& scan,
                                                      const IntegrationOptions& options) {
  IntegrationOptions scan_options = options;
  if (scan.region) scan_options.region = scan.region;
  return model_.Integrate(scan.points, scan.misses, scan.origin, scan.max_range, scan_options);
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
  StatusOr<PlanResult> plan = planner.Plan(model_, sensor_, *robot_, request, stop);
  if (!plan.ok()) return plan.status();
  PlannedViews planned;
  planned.stop = stop_tracker_.Suggest(*plan, request.metric, model_.scans_integrated(), criteria);
  planned.plan = std::move(*plan);
  return planned;
}

}  // namespace vantage
