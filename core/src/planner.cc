#include "vantage/planner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iterator>
#include <mutex>
#include <stdexcept>

#include "simd/ray_walker.h"
#include "vantage/metric.h"
#include "vantage/registry.h"
#include "vantage/workspace_grid.h"

namespace vantage {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Ray counts of one trace, and with `distinct` the distinct voxels per class (a pass over the
// trace with marks, so it is left for the views a plan returns).
ViewStats ComputeStats(const ViewTrace& trace, bool distinct, VoxelMarks& marks) {
  ViewStats stats;
  stats.rays = trace.rays.size();
  stats.voxel_visits = trace.voxels.size();
  for (const TracedRay& ray : trace.rays) stats.rays_hit_occupied += ray.hit_occupied ? 1 : 0;
  if (!distinct) return stats;
  marks.Reset();
  // Counted without branches: whether a voxel was seen before is a coin toss where rays overlap.
  std::uint64_t free = 0, unknown = 0, occupied = 0;
  for (const TracedVoxel& voxel : trace.voxels) {
    const std::uint64_t fresh = marks.MarkCount(voxel.index);
    free += fresh & (voxel.voxel_class == VoxelClass::kFree ? 1u : 0u);
    unknown += fresh & (voxel.voxel_class == VoxelClass::kUnknown ? 1u : 0u);
    occupied += fresh & (voxel.voxel_class == VoxelClass::kOccupied ? 1u : 0u);
  }
  stats.free = free;
  stats.unknown = unknown;
  stats.occupied = occupied;
  return stats;
}

}  // namespace

namespace internal {

struct PlanScratch {
  ViewTrace trace;
  VoxelMarks metric_marks;
  VoxelMarks stats_marks;
};

}  // namespace internal

namespace {

// Traces and scores every view on the pool. The views' slots are filled in place; the first stop
// status seen ends the loop early.
Status ScoreViews(ThreadPool& pool, const WorkspaceGrid& grid, const Sensor& sensor,
                  const VisibilityEngine& engine, const Metric& metric, double min_overlap,
                  bool distinct_counts, const StopCheck& stop,
                  std::vector<internal::PlanScratch>& scratch, std::vector<ScoredView>* views) {
  const EvaluationContext context{grid, sensor, grid.model().config().band};
  std::atomic<bool> stopped{false};
  std::mutex stop_mutex;
  Status stop_status;
  pool.ParallelFor(views->size(), [&](std::size_t i, std::size_t slot) {
    if (stopped.load(std::memory_order_relaxed)) return;
    if (Status status = PollStop(stop); !status.ok()) {
      std::lock_guard<std::mutex> lock(stop_mutex);
      if (!stopped.exchange(true)) stop_status = status;
      return;
    }
    internal::PlanScratch& mine = scratch[slot];
    if (mine.metric_marks.size() != grid.size()) mine.metric_marks.Resize(grid.size());
    if (distinct_counts && mine.stats_marks.size() != grid.size()) {
      mine.stats_marks.Resize(grid.size());
    }
    ScoredView& scored = (*views)[i];
    engine.Trace(scored.view.sensor_pose, &mine.trace, stop ? &stop : nullptr);
    if (mine.trace.stopped) {
      std::lock_guard<std::mutex> lock(stop_mutex);
      if (!stopped.exchange(true)) stop_status = PollStop(stop);
      return;
    }
    scored.stats = ComputeStats(mine.trace, distinct_counts, mine.stats_marks);
    const double overlap = scored.stats.rays == 0
                               ? 0.0
                               : double(scored.stats.rays_hit_occupied) / double(scored.stats.rays);
    if (min_overlap > 0 && overlap < min_overlap) {
      scored.overlap_rejected = true;
      scored.score = 0;
    } else {
      mine.metric_marks.Reset();
      scored.score = metric.Score(mine.trace, context, mine.metric_marks);
    }
    if (!std::isfinite(scored.score)) {
      throw std::logic_error("metric returned a non-finite score");
    }
  });
  return stop_status;
}

// The distinct voxel counts of the views a plan returns, traced again on the pool.
Status CountDistinctVoxels(ThreadPool& pool, const WorkspaceGrid& grid,
                           const VisibilityEngine& engine, const StopCheck& stop,
                           std::vector<internal::PlanScratch>& scratch,
                           std::vector<ScoredView>* views) {
  std::atomic<bool> stopped{false};
  pool.ParallelFor(views->size(), [&](std::size_t i, std::size_t slot) {
    if (stopped.load(std::memory_order_relaxed)) return;
    internal::PlanScratch& mine = scratch[slot];
    if (mine.stats_marks.size() != grid.size()) mine.stats_marks.Resize(grid.size());
    ScoredView& view = (*views)[i];
    engine.Trace(view.view.sensor_pose, &mine.trace, stop ? &stop : nullptr);
    if (mine.trace.stopped) {
      stopped = true;
      return;
    }
    view.stats = ComputeStats(mine.trace, /*distinct=*/true, mine.stats_marks);
  });
  return stopped ? PollStop(stop) : Status::Ok();
}

// The greedy set (Selection::kGreedySet), lazily: `scored` (sorted best first, scored alone) is
// left holding the views chosen, in the order chosen, each with its marginal score. A candidate's
// last marginal utility bounds its next (for a submodular metric), so only the candidate with the
// best bound is scored again, and it is taken once its fresh value is still the best.
Status SelectGreedySet(const WorkspaceGrid& grid, const Sensor& sensor,
                       const VisibilityEngine& engine, const Metric& metric,
                       const PlanRequest& request, const StopCheck& stop,
                       internal::PlanScratch& scratch, std::vector<ScoredView>* scored) {
  const EvaluationContext context{grid, sensor, grid.model().config().band};
  if (scratch.metric_marks.size() != grid.size()) scratch.metric_marks.Resize(grid.size());
  std::vector<std::uint8_t> seen(grid.size(), 0);
  auto trace = [&](const ScoredView& view) {
    engine.Trace(view.view.sensor_pose, &scratch.trace, stop ? &stop : nullptr);
    return scratch.trace.stopped ? PollStop(stop) : Status::Ok();
  };
  auto take = [&](ScoredView view, std::vector<ScoredView>* chosen) {
    VANTAGE_RETURN_IF_ERROR(trace(view));
    for (const TracedVoxel& voxel : scratch.trace.voxels) {
      if (voxel.voxel_class == VoxelClass::kUnknown) seen[voxel.index] = 1;
    }
    chosen->push_back(std::move(view));
    return Status::Ok();
  };
  std::vector<ScoredView> chosen;
  std::vector<ScoredView> rest(std::make_move_iterator(scored->begin() + 1),
                               std::make_move_iterator(scored->end()));
  VANTAGE_RETURN_IF_ERROR(take(std::move(scored->front()), &chosen));
  std::vector<bool> fresh(rest.size(), false);
  const std::size_t k = std::size_t(request.top_k);
  while (chosen.size() < k && !rest.empty()) {
    VANTAGE_RETURN_IF_ERROR(PollStop(stop));
    std::size_t best = 0;
    for (std::size_t i = 1; i < rest.size(); ++i) {
      if (rest[i].utility > rest[best].utility ||
          (rest[i].utility == rest[best].utility &&
           rest[i].candidate_index < rest[best].candidate_index)) {
        best = i;
      }
    }
    if (fresh[best]) {
      VANTAGE_RETURN_IF_ERROR(take(std::move(rest[best]), &chosen));
      rest.erase(rest.begin() + long(best));
      fresh.erase(fresh.begin() + long(best));
      std::fill(fresh.begin(), fresh.end(), false);
      continue;
    }
    // Its gain given the chosen views: the voxels they see, where unknown, count as known.
    ScoredView& view = rest[best];
    if (!view.overlap_rejected) {
      VANTAGE_RETURN_IF_ERROR(trace(view));
      for (TracedVoxel& voxel : scratch.trace.voxels) {
        if (voxel.voxel_class == VoxelClass::kUnknown && seen[voxel.index] != 0) {
          voxel.voxel_class = VoxelClass::kFree;
        }
      }
      scratch.metric_marks.Reset();
      view.score = metric.Score(scratch.trace, context, scratch.metric_marks);
      if (!std::isfinite(view.score)) throw std::logic_error("metric returned a non-finite score");
    }
    view.utility = view.score - request.motion_cost_weight * view.motion_cost;
    fresh[best] = true;
  }
  *scored = std::move(chosen);
  return Status::Ok();
}

}  // namespace

const char* SelectionName(Selection selection) {
  return selection == Selection::kGreedySet ? "greedy_set" : "independent";
}

StatusOr<Selection> SelectionFromName(const std::string& name) {
  if (name == "independent" || name.empty()) return Selection::kIndependent;
  if (name == "greedy_set") return Selection::kGreedySet;
  return Status::InvalidArgument("selection must be one of: independent, greedy_set; got '" +
                                 name.substr(0, 40) + "'");
}

Planner::Planner(ThreadPool& pool) : pool_(pool) {}
Planner::~Planner() = default;

std::unique_ptr<Planner::Scratch> Planner::TakeScratch() const {
  std::unique_ptr<Scratch> scratch;
  {
    std::lock_guard<std::mutex> lock(scratch_mutex_);
    if (!free_scratch_.empty()) {
      scratch = std::move(free_scratch_.back());
      free_scratch_.pop_back();
    }
  }
  if (!scratch) scratch = std::make_unique<Scratch>();
  if (scratch->size() < pool_.slots()) scratch->resize(pool_.slots());
  return scratch;
}

void Planner::ReleaseScratch() const {
  std::vector<std::unique_ptr<Scratch>> gone;
  {
    std::lock_guard<std::mutex> lock(scratch_mutex_);
    gone.swap(free_scratch_);
  }
  for (const RayWalk walk : {RayWalk::kScalar, RayWalk::kAvx512}) {
    internal::WalkerFor(walk).ReleaseBuffers();
  }
}

void Planner::GiveBack(std::unique_ptr<Scratch> scratch) const {
  // Kept only up to a size: a plan of a huge sensor must not hold its traces' memory for good.
  constexpr std::size_t kRetainedBytes = std::size_t(512) << 20;
  std::size_t bytes = 0;
  for (const internal::PlanScratch& slot : *scratch) {
    bytes += slot.trace.voxels.capacity() * sizeof(TracedVoxel) +
             slot.trace.rays.capacity() * sizeof(TracedRay) + slot.metric_marks.size() +
             slot.stats_marks.size();
  }
  if (bytes > kRetainedBytes) return;
  std::lock_guard<std::mutex> lock(scratch_mutex_);
  free_scratch_.push_back(std::move(scratch));
}

bool IsFeasibleView(const PartialModel& model, const Robot& robot, const View& view) {
  if (!robot.IsFeasible(view.state)) return false;
  const std::optional<VoxelKey> key = model.KeyOf(view.sensor_pose.translation());
  if (!key) return false;
  const VoxelClass origin_class = model.Classify(*key);
  if (origin_class == VoxelClass::kOccupied) return false;
  return !(origin_class == VoxelClass::kUnknown && model.InWorkspace(*key));
}

namespace {

// The request's own fields; the strategies are checked where they are made.
Status ValidatePlanRequest(const PlanRequest& request, const Robot& robot) {
  if (request.top_k < 1 || request.top_k > 10000) {
    return Status::InvalidArgument("top_k must be in [1, 10000], got " +
                                   std::to_string(request.top_k));
  }
  if (!(request.motion_cost_weight >= 0) || !std::isfinite(request.motion_cost_weight)) {
    return Status::InvalidArgument("motion_cost_weight must be >= 0 and finite");
  }
  if (!(request.min_overlap >= 0 && request.min_overlap <= 1)) {
    return Status::InvalidArgument("min_overlap must be in [0, 1]");
  }
  if (request.current_state) {
    VANTAGE_RETURN_IF_ERROR(robot.ValidateState(*request.current_state, "current_robot_pose"));
  } else if (request.motion_cost_weight > 0) {
    return Status::InvalidArgument("motion_cost_weight > 0 needs current_robot_pose");
  }
  return Status::Ok();
}

}  // namespace

StatusOr<PlanResult> Planner::Plan(const PartialModel& model, const Sensor& sensor,
                                   const Robot& robot, const PlanRequest& request,
                                   const StopCheck& stop) const {
  VANTAGE_RETURN_IF_ERROR(ValidatePlanRequest(request, robot));
  StatusOr<std::unique_ptr<SynthesisMethod>> synthesis =
      MakeSynthesisMethod(request.synthesis, request.synthesis_params);
  if (!synthesis.ok()) return synthesis.status();
  StatusOr<std::unique_ptr<Metric>> metric = MakeMetric(request.metric, request.metric_params);
  if (!metric.ok()) return metric.status();
  return Plan(model, sensor, robot, request, **synthesis, **metric, stop);
}

StatusOr<PlanResult> Planner::Plan(const PartialModel& model, const Sensor& sensor,
                                   const Robot& robot, const PlanRequest& request,
                                   const SynthesisMethod& synthesis, Metric& metric,
                                   const StopCheck& stop) const {
  const Clock::time_point start = Clock::now();
  VANTAGE_RETURN_IF_ERROR(ValidatePlanRequest(request, robot));
  if (!model.HasMeasurements()) {
    return Status::FailedPrecondition("no scan integrated yet: integrate a scan before planning");
  }

  PlanResult result;
  Clock::time_point phase = Clock::now();
  const WorkspaceGrid grid(model);
  VANTAGE_RETURN_IF_ERROR(PollStop(stop));
  StatusOr<std::unique_ptr<VisibilityEngine>> engine = MakeEngine(request.engine, grid, sensor);
  if (!engine.ok()) return engine.status();
  VANTAGE_RETURN_IF_ERROR(PollStop(stop));
  VANTAGE_RETURN_IF_ERROR(
      metric.Prepare(EvaluationContext{grid, sensor, model.config().band}, stop));
  result.timings.snapshot_ms = MillisecondsSince(phase);

  phase = Clock::now();
  const SynthesisContext synthesis_context{model, grid, sensor, robot,
                                           model.config().workspace.Center()};
  StatusOr<std::vector<View>> candidates = synthesis.GenerateViews(synthesis_context, stop);
  if (!candidates.ok()) return candidates.status();
  result.candidates = static_cast<std::uint32_t>(candidates->size());
  std::vector<ScoredView> scored;
  for (std::size_t i = 0; i < candidates->size(); ++i) {
    if (i % 256 == 255) VANTAGE_RETURN_IF_ERROR(PollStop(stop));
    View& view = (*candidates)[i];
    ScoredView candidate;
    if (!view.state.empty()) {
      // A sampled state: its pose is the robot's own, nothing to solve.
      VANTAGE_RETURN_IF_ERROR(robot.ValidateState(view.state, "synthesis state"));
      candidate.view = std::move(view);
    } else {
      std::optional<RobotState> state = robot.StateForSensorPose(view.sensor_pose);
      if (!state) continue;
      candidate.view = View{robot.ReachedSensorPose(*state, view.sensor_pose), std::move(*state)};
    }
    candidate.candidate_index = static_cast<std::uint32_t>(i);
    if (IsFeasibleView(model, robot, candidate.view)) scored.push_back(std::move(candidate));
  }
  result.feasible = static_cast<std::uint32_t>(scored.size());
  result.timings.synthesis_ms = MillisecondsSince(phase);
  VANTAGE_RETURN_IF_ERROR(PollStop(stop));
  const std::uint64_t rays = std::uint64_t(scored.size()) * sensor.rays().size();
  if (request.max_traced_rays > 0 && rays > request.max_traced_rays) {
    return Status::ResourceExhausted(
        std::to_string(scored.size()) + " feasible candidates x " +
        std::to_string(sensor.rays().size()) + " rays = " + std::to_string(rays) +
        " rays to trace, more than the cap of " + std::to_string(request.max_traced_rays) +
        " a plan; ask for fewer candidates (synthesis params) or use a smaller sensor");
  }

  phase = Clock::now();
  // The distinct counts are wanted for the views returned only; when that is every view, they are
  // counted on the first pass instead of tracing the views again.
  const bool returns_all = std::size_t(request.top_k) >= scored.size();
  std::unique_ptr<Scratch> scratch = TakeScratch();
  const Status scored_all = ScoreViews(pool_, grid, sensor, **engine, metric, request.min_overlap,
                                       /*distinct_counts=*/returns_all, stop, *scratch, &scored);
  if (!scored_all.ok()) {
    GiveBack(std::move(scratch));
    return scored_all;
  }
  for (ScoredView& view : scored) {
    if (request.current_state) {
      view.motion_cost = robot.MotionCost(*request.current_state, view.view.state);
    }
    view.utility = view.score - request.motion_cost_weight * view.motion_cost;
    result.voxel_visits += view.stats.voxel_visits;
  }
  std::sort(scored.begin(), scored.end(), [](const ScoredView& a, const ScoredView& b) {
    if (a.utility != b.utility) return a.utility > b.utility;
    return a.candidate_index < b.candidate_index;
  });
  if (request.selection == Selection::kGreedySet && request.top_k > 1 && scored.size() > 1) {
    const Status selected =
        SelectGreedySet(grid, sensor, **engine, metric, request, stop, (*scratch)[0], &scored);
    if (!selected.ok()) {
      GiveBack(std::move(scratch));
      return selected;
    }
  }
  if (scored.size() > std::size_t(request.top_k)) scored.resize(std::size_t(request.top_k));
  const Status counted = returns_all
                             ? Status::Ok()
                             : CountDistinctVoxels(pool_, grid, **engine, stop, *scratch, &scored);
  GiveBack(std::move(scratch));
  VANTAGE_RETURN_IF_ERROR(counted);
  result.views = std::move(scored);
  // Costs between every two views: up to a thousand views (a million costs).
  if (result.views.size() <= 1000) {
    result.visiting_order =
        VisitingOrder(robot, request.current_state, result.views, &result.visiting_cost);
  }
  result.timings.evaluation_ms = MillisecondsSince(phase);
  result.timings.total_ms = MillisecondsSince(start);
  return result;
}

namespace {

std::vector<View> ViewsOfPoses(const std::vector<Pose>& sensor_poses) {
  std::vector<View> views(sensor_poses.size());
  for (std::size_t i = 0; i < sensor_poses.size(); ++i) views[i].sensor_pose = sensor_poses[i];
  return views;
}

}  // namespace

StatusOr<Planner::Evaluation> Planner::Evaluate(
    const PartialModel& model, const Sensor& sensor, const Robot& robot,
    const std::vector<Pose>& sensor_poses, const std::string& metric_name,
    const ParamMap& metric_params, EngineKind engine_kind, const StopCheck& stop) const {
  return Evaluate(model, sensor, robot, ViewsOfPoses(sensor_poses), metric_name, metric_params,
                  engine_kind, stop);
}

StatusOr<Planner::Evaluation> Planner::Evaluate(const PartialModel& model, const Sensor& sensor,
                                                const Robot& robot,
                                                const std::vector<Pose>& sensor_poses,
                                                Metric& metric, EngineKind engine_kind,
                                                const StopCheck& stop) const {
  return Evaluate(model, sensor, robot, ViewsOfPoses(sensor_poses), metric, engine_kind, stop);
}

StatusOr<Planner::Evaluation> Planner::Evaluate(const PartialModel& model, const Sensor& sensor,
                                                const Robot& robot, std::vector<View> views,
                                                const std::string& metric_name,
                                                const ParamMap& metric_params,
                                                EngineKind engine_kind,
                                                const StopCheck& stop) const {
  StatusOr<std::unique_ptr<Metric>> metric = MakeMetric(metric_name, metric_params);
  if (!metric.ok()) return metric.status();
  return Evaluate(model, sensor, robot, std::move(views), **metric, engine_kind, stop);
}

StatusOr<Planner::Evaluation> Planner::Evaluate(const PartialModel& model, const Sensor& sensor,
                                                const Robot& robot, std::vector<View> views,
                                                Metric& metric, EngineKind engine_kind,
                                                const StopCheck& stop) const {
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
  std::unique_ptr<Scratch> scratch = TakeScratch();
  const Status scored = ScoreViews(pool_, grid, sensor, **engine, metric, 0.0,
                                   /*distinct_counts=*/true, stop, *scratch, &evaluation.views);
  GiveBack(std::move(scratch));
  VANTAGE_RETURN_IF_ERROR(scored);
  for (ScoredView& view : evaluation.views) {
    view.utility = view.score;
    evaluation.voxel_visits += view.stats.voxel_visits;
  }
  return evaluation;
}

}  // namespace vantage
