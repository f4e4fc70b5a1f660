// Evaluate: client-supplied views (sensor poses or robot states) scored with a metric.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "planner_internal.h"
#include "vantage/registry.h"

namespace vantage {
namespace {

std::vector<View> ViewsOfPoses(const std::vector<Pose>& sensor_poses) {
  std::vector<View> views(sensor_poses.size());
  for (std::size_t i = 0; i < sensor_poses.size(); ++i) views[i].sensor_pose = sensor_poses[i];
  return views;
}

}  // namespace

StatusOr<Planner::Evaluation> Planner::Evaluate(const PartialModel& model, const Sensor& sensor,
                                                const Robot& robot,
                                                const std::vector<Pose>& sensor_poses,
                                                const std::string& metric_name,
                                                const ParamMap& metric_params,
                                                EngineKind engine_kind, const StopCheck& stop,
                                                const std::function<void()>& model_released) const {
  return Evaluate(model, sensor, robot, ViewsOfPoses(sensor_poses), metric_name, metric_params,
                  engine_kind, stop, model_released);
}

StatusOr<Planner::Evaluation> Planner::Evaluate(const PartialModel& model, const Sensor& sensor,
                                                const Robot& robot,
                                                const std::vector<Pose>& sensor_poses,
                                                Metric& metric, EngineKind engine_kind,
                                                const StopCheck& stop,
                                                const std::function<void()>& model_released) const {
  return Evaluate(model, sensor, robot, ViewsOfPoses(sensor_poses), metric, engine_kind, stop,
                  model_released);
}

StatusOr<Planner::Evaluation> Planner::Evaluate(const PartialModel& model, const Sensor& sensor,
                                                const Robot& robot, std::vector<View> views,
                                                const std::string& metric_name,
                                                const ParamMap& metric_params,
                                                EngineKind engine_kind, const StopCheck& stop,
                                                const std::function<void()>& model_released) const {
  StatusOr<std::unique_ptr<Metric>> metric = MakeMetric(metric_name, metric_params);
  if (!metric.ok()) return metric.status();
  return Evaluate(model, sensor, robot, std::move(views), **metric, engine_kind, stop,
                  model_released);
}

StatusOr<Planner::Evaluation> Planner::Evaluate(const PartialModel& model, const Sensor& sensor,
                                                const Robot& robot, std::vector<View> views,
                                                Metric& metric, EngineKind engine_kind,
                                                const StopCheck& stop,
                                                const std::function<void()>& model_released) const {
  for (std::size_t i = 0; i < views.size(); ++i) {
    if (views[i].state.empty()) continue;
    VANTAGE_RETURN_IF_ERROR(
        robot.ValidateState(views[i].state, "views[" + std::to_string(i) + "].state"));
  }
  const WorkspaceGrid grid(model);
  VANTAGE_RETURN_IF_ERROR(PollStop(stop));
  StatusOr<std::unique_ptr<VisibilityEngine>> engine = MakeEngine(engine_kind, grid, sensor);
  if (!engine.ok()) return engine.status();
  VANTAGE_RETURN_IF_ERROR(PollStop(stop));
  VANTAGE_RETURN_IF_ERROR(
      metric.Prepare(EvaluationContext{grid, sensor, model.config().band}, stop));
  Evaluation evaluation;
  for (std::size_t i = 0; i < views.size(); ++i) {
    if (i % 256 == 255) VANTAGE_RETURN_IF_ERROR(PollStop(stop));
    ScoredView view;
    if (!views[i].state.empty()) {
      view.view.state = std::move(views[i].state);
      view.view.sensor_pose = robot.SensorPose(view.view.state);
    } else {
      view.view.state = robot.StateForSensorPose(views[i].sensor_pose).value_or(RobotState{});
      view.view.sensor_pose = view.view.state.empty()
                                  ? views[i].sensor_pose
                                  : robot.ReachedSensorPose(view.view.state, views[i].sensor_pose);
    }
    view.candidate_index = static_cast<std::uint32_t>(i);
    evaluation.feasible.push_back(!view.view.state.empty() &&
                                  IsFeasibleView(model, robot, view.view));
    evaluation.views.push_back(std::move(view));
  }
  // From here the fast engine reads its snapshot (the grid) alone.
  if (model_released && engine_kind == EngineKind::kFast) model_released();
  {
    const ScratchLease scratch(*this);
    VANTAGE_RETURN_IF_ERROR(internal::ScoreViews(pool_, grid, sensor, **engine, metric, 0.0,
                                                 /*distinct_counts=*/true, stop, *scratch,
                                                 &evaluation.views));
  }
  for (ScoredView& view : evaluation.views) {
    view.utility = view.score;
    evaluation.voxel_visits += view.stats.voxel_visits;
  }
  return evaluation;
}

}  // namespace vantage
