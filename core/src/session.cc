#include "vantage/session.h"

namespace vantage {

Status ValidateSessionConfig(const SessionConfig& config) {
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(config.model));
  VANTAGE_RETURN_IF_ERROR(ValidateSensorConfig(config.sensor));
  return ValidateFreeFlyerConfig(config.robot);
}

StatusOr<PlanningSession> PlanningSession::Create(const SessionConfig& config) {
  VANTAGE_RETURN_IF_ERROR(ValidateSessionConfig(config));
  StatusOr<PartialModel> model = PartialModel::Create(config.model);
  if (!model.ok()) return model.status();
  return PlanningSession(config, std::move(*model));
}

PlanningSession::PlanningSession(SessionConfig config, PartialModel model)
    : config_(std::move(config)),
      model_(std::move(model)),
      sensor_(config_.sensor),
      robot_(config_.robot) {}

StatusOr<IntegrationStats> PlanningSession::Integrate(const Scan& scan,
                                                      const IntegrationOptions& options) {
  if (!scan.sensor_pose.matrix().allFinite()) {
    return Status::InvalidArgument("sensor_pose must be finite");
  }
  const double max_range = scan.max_range.value_or(config_.sensor.max_depth);
  IntegrationOptions scan_options = options;
  if (scan.region) scan_options.region = scan.region;
  const Vec3 origin = scan.sensor_pose.translation();
  if (scan.frame == ScanFrame::kWorld) {
    return model_.Integrate(scan.points, scan.misses, origin, max_range, scan_options);
  }
  std::vector<Vec3> points(scan.points.size()), misses(scan.misses.size());
  for (std::size_t i = 0; i < scan.points.size(); ++i)
    points[i] = scan.sensor_pose * scan.points[i];
  for (std::size_t i = 0; i < scan.misses.size(); ++i) {
    misses[i] = scan.sensor_pose.linear() * scan.misses[i];
  }
  return model_.Integrate(points, misses, origin, max_range, scan_options);
}

StatusOr<PlannedViews> PlanningSession::Plan(const Planner& planner, const PlanRequest& request,
                                             const StopCriteria& criteria,
                                             const StopCheck& stop) const {
  VANTAGE_RETURN_IF_ERROR(ValidateStopCriteria(criteria));
  StatusOr<PlanResult> plan = planner.Plan(model_, sensor_, robot_, request, stop);
  if (!plan.ok()) return plan.status();
  PlannedViews planned;
  planned.stop = stop_tracker_.Suggest(*plan, request.metric, model_.scans_integrated(), criteria);
  planned.plan = std::move(*plan);
  return planned;
}

}  // namespace vantage
