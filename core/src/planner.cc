// The planner: the plan itself (synthesis, feasibility, scoring, ranking, top k) and its scratch
// sets. Scoring views is in view_scoring.cc, the greedy set in greedy_set.cc, Evaluate in
// evaluate.cc.
#include "vantage/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plan_navigation.h"
#include "planner_internal.h"
#include "simd/ray_walker.h"
#include "vantage/metric.h"
#include "vantage/registry.h"
#include "vantage/visiting_order.h"
#include "vantage/workspace_grid.h"

namespace vantage {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

const char* SelectionName(Selection selection) {
  switch (selection) {
    case Selection::kGreedySet:
      return "greedy_set";
    case Selection::kSetCover:
      return "set_cover";
    default:
      return "independent";
  }
}

StatusOr<Selection> SelectionFromName(const std::string& name) {
  if (name == "independent" || name.empty()) return Selection::kIndependent;
  if (name == "greedy_set") return Selection::kGreedySet;
  if (name == "set_cover") return Selection::kSetCover;
  return Status::InvalidArgument(
      "selection must be one of: independent, greedy_set, set_cover; got '" + name.substr(0, 40) +
      "'");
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

int PlanRayStride(const SensorConfig& sensor, int ray_stride) {
  if (ray_stride > 0) return ray_stride;
  const auto rays = [&](int stride) {
    const SensorConfig thinned = SubsampledSensor(sensor, stride);
    return std::uint64_t(thinned.width) * std::uint64_t(thinned.height);
  };
  int stride = 1;
  while (rays(stride) > kAutoPlanRays && stride < kMaxRayStride) ++stride;
  return stride;
}

int PlanCoarseStride(const SensorConfig& traced, int coarse_stride, double resolution,
                     double distance) {
  if (coarse_stride > 0) return coarse_stride;
  // The pinhole's spacing of neighbouring rays at the image centre, the wider of the two axes.
  const double spacing =
      distance * std::max(2 * std::tan(traced.horizontal_fov_deg * M_PI / 360) / traced.width,
                          2 * std::tan(traced.vertical_fov_deg * M_PI / 360) / traced.height);
  int stride = 1;
  while (stride < 4) {
    const SensorConfig coarse = SubsampledSensor(traced, 2 * stride);
    if (2 * stride * spacing > kCoarseRaySpacing * resolution ||
        std::uint64_t(coarse.width) * std::uint64_t(coarse.height) < kMinCoarseRays) {
      break;
    }
    stride *= 2;
  }
  return stride;
}

SensorConfig SubsampledSensor(const SensorConfig& sensor, int stride) {
  SensorConfig thinned = sensor;
  thinned.width = (sensor.width + stride - 1) / stride;
  thinned.height = (sensor.height + stride - 1) / stride;
  return thinned;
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

std::string Mib(std::uint64_t bytes) {
  if (bytes < (std::uint64_t(1) << 20)) return std::to_string((bytes + 1023) >> 10) + " KiB";
  return std::to_string(bytes >> 20) + " MiB";
}

// Sets aside each thread's per-ray buffers and its share of the traces, and returns the voxels a
// thread's trace (with its walk's buffers) may hold. A thread holds one chunk of a view's rays at a
// time (ChunkRows), so both follow the chunk, not the sensor.
StatusOr<std::size_t> ReserveTraces(PlanMemory& memory, const WorkspaceGrid& grid,
                                    const VisibilityEngine& engine, std::size_t threads) {
  const std::uint64_t rays =
      std::uint64_t(engine.chunk_rows()) * std::uint64_t(engine.sensor().config().width);
  // The walk's per-ray buffers (ray spans, lanes, tags and spans, the direct records, the rays
  // that meet the workspace) and the metric's and the stats' marks, a byte a cell each.
  constexpr std::uint64_t kBytesPerRay = 48;
  const std::uint64_t fixed = threads * (rays * kBytesPerRay + 2 * std::uint64_t(grid.size()));
  VANTAGE_RETURN_IF_ERROR(
      memory.Reserve(fixed, "the plan's per-ray buffers (" + std::to_string(rays) + " rays x " +
                                std::to_string(threads) + " threads, " + Mib(fixed) + ")"));
  // A ray crosses at most dim x + dim y + dim z cells; the walk holds its records and their
  // layout, and may double a buffer once more (the factor 3 of the AVX-512 walk's check).
  const std::uint64_t ray_cells = std::uint64_t(grid.dim(0) + grid.dim(1) + grid.dim(2));
  const std::uint64_t most = 3 * rays * ray_cells;
  const std::uint64_t least = std::max<std::uint64_t>(4 * rays, 512 * ray_cells);
  // Half of what is left at most: scans and other plans still find room meanwhile.
  const std::uint64_t share = memory.Available() / 2 / threads / sizeof(TracedVoxel);
  const std::uint64_t grant = std::min(most, share);
  if (grant < least) {
    return Status::ResourceExhausted("the plan's traces: each of " + std::to_string(threads) +
                                     " threads needs at least " + Mib(least * sizeof(TracedVoxel)) +
                                     " for " + std::to_string(rays) +
                                     " rays and half of what the memory budgets have left (a "
                                     "server's --max-memory-mb and "
                                     "quotas) allows " +
                                     Mib(share * sizeof(TracedVoxel)) +
                                     "; use a smaller sensor (sensor.width, sensor.height) or try "
                                     "again after sessions end")
        .WithSubject("plan:trace_memory");
  }
  VANTAGE_RETURN_IF_ERROR(
      memory.Reserve(grant * threads * sizeof(TracedVoxel),
                     "the plan's traces (" + Mib(grant * threads * sizeof(TracedVoxel)) + ")"));
  return std::size_t(grant);
}

// What the metric's preparation, the synthesis and a greedy set hold per workspace voxel.
Status ReserveWorkspaceWork(const PlanRequest& request, const WorkspaceGrid& grid,
                            const SynthesisMethod& synthesis, const Metric& metric) {
  if (request.memory == nullptr) return Status::Ok();
  const std::uint64_t bytes =
      metric.WorkspaceBytes(grid) + synthesis.WorkspaceBytes(grid) +
      (request.selection == Selection::kGreedySet ? std::uint64_t(grid.size()) : 0);
  if (bytes == 0) return Status::Ok();
  return request.memory->Reserve(
      bytes, "the plan's metric, synthesis and selection over the workspace (" + Mib(bytes) + ")");
}

// The median distance of the candidates' sensors from the workspace's centre.
double MedianDistance(const std::vector<ScoredView>& views, const WorkspaceGrid& grid) {
  if (views.empty()) return 0;
  const Vec3 centre = grid.model().config().workspace.Center();
  std::vector<double> distances;
  distances.reserve(views.size());
  for (const ScoredView& view : views) {
    distances.push_back((view.view.sensor_pose.translation() - centre).norm());
  }
  std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  return distances[distances.size() / 2];
}

// The server's cap on a plan's work (PlanRequest::max_traced_rays): every feasible candidate on
// every ray, or with a coarse pass every candidate on its rays and the best `keep` on every ray.
Status CheckTracedRays(const PlanRequest& request, const SensorConfig& sensor,
                       std::size_t candidates, int coarse_stride, std::size_t keep) {
  const std::uint64_t every_ray = std::uint64_t(sensor.width) * std::uint64_t(sensor.height);
  std::uint64_t rays = std::uint64_t(candidates) * every_ray;
  std::string work =
      std::to_string(candidates) + " feasible candidates x " + std::to_string(every_ray) + " rays";
  if (coarse_stride > 1) {
    const SensorConfig coarse = SubsampledSensor(sensor, coarse_stride);
    const std::uint64_t coarse_rays = std::uint64_t(coarse.width) * std::uint64_t(coarse.height);
    rays = std::uint64_t(candidates) * coarse_rays + std::uint64_t(keep) * every_ray;
    work = std::to_string(candidates) + " feasible candidates x " + std::to_string(coarse_rays) +
           " rays (the coarse pass) + " + std::to_string(keep) + " x " + std::to_string(every_ray) +
           " rays";
  }
  if (request.max_traced_rays == 0 || rays <= request.max_traced_rays) return Status::Ok();
  return Status::ResourceExhausted(work + " = " + std::to_string(rays) +
                                   " rays to trace, more than the cap of " +
                                   std::to_string(request.max_traced_rays) +
                                   " a plan; ask for fewer candidates (synthesis params) or use a "
                                   "smaller sensor")
      .WithSubject("server:max_plan_rays");
}

// The request's own fields; the strategies are checked where they are made.
Status ValidatePlanRequest(const PlanRequest& request, const Robot& robot) {
  if (request.ray_stride < 0 || request.ray_stride > kMaxRayStride) {
    return Status::InvalidArgument("ray_stride must be in [0, " + std::to_string(kMaxRayStride) +
                                   "] (0: automatic), got " + std::to_string(request.ray_stride));
  }
  if (request.coarse_stride < 0 || request.coarse_stride > kMaxRayStride) {
    return Status::InvalidArgument("coarse_stride must be in [0, " + std::to_string(kMaxRayStride) +
                                   "] (0: automatic), got " +
                                   std::to_string(request.coarse_stride));
  }
  if (request.shortlist < 1 || request.shortlist > 10000) {
    return Status::InvalidArgument("shortlist must be in [1, 10000], got " +
                                   std::to_string(request.shortlist));
  }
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
  if (request.selection == Selection::kSetCover && request.metric != "fig" &&
      request.metric != "vuv") {
    return Status::InvalidArgument(
        "selection set_cover covers voxels as fig or vuv counts them; metric '" +
        request.metric.substr(0, 40) + "' is not one of those (greedy_set takes any metric)");
  }
  if (request.current_state) {
    VANTAGE_RETURN_IF_ERROR(robot.ValidateState(*request.current_state, "current_robot_pose"));
  } else if (request.motion_cost_weight > 0) {
    return Status::InvalidArgument("motion_cost_weight > 0 needs current_robot_pose");
  }
  return internal::ValidateNavigationRequest(request);
}

// The synthesised candidates with a state each, those that pass the feasibility filter.
StatusOr<std::vector<ScoredView>> FeasibleCandidates(const SynthesisContext& context,
                                                     const SynthesisMethod& synthesis,
                                                     const StopCheck& stop,
                                                     std::uint32_t* synthesised) {
  StatusOr<std::vector<View>> candidates = synthesis.GenerateViews(context, stop);
  if (!candidates.ok()) return candidates.status();
  *synthesised = static_cast<std::uint32_t>(candidates->size());
  const Robot& robot = context.robot;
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
    if (IsFeasibleView(context.model, robot, candidate.view)) {
      scored.push_back(std::move(candidate));
    }
  }
  return scored;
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
  // A thinned sensor is planned as a sensor of its own, stride 1.
  if (const int stride = PlanRayStride(sensor.config(), request.ray_stride); stride > 1) {
    const Sensor thinned(SubsampledSensor(sensor.config(), stride));
    PlanRequest every_ray = request;
    every_ray.ray_stride = 1;
    // A sensor thinned already gets no automatic coarse pass: the two thinnings together lost
    // 7 % of the best gain at 640x480 and 5 mm (vantage-bench --ray-stride).
    if (every_ray.coarse_stride == 0) every_ray.coarse_stride = 1;
    StatusOr<PlanResult> result = Plan(model, thinned, robot, every_ray, synthesis, metric, stop);
    if (result.ok()) result->ray_stride = stride;
    return result;
  }
  if (!model.WorkspaceReached()) {
    return Status::FailedPrecondition(
        std::to_string(model.scans_integrated()) +
        (model.scans_integrated() == 1 ? " scan was" : " scans were") +
        " integrated, but no point or ray of them " + model.NoWorkspaceVoxelSentence() +
        "; plan after a scan that sees the object");
  }
  if (!model.HasMeasurements()) {
    return Status::FailedPrecondition("no scan integrated yet: integrate a scan before planning");
  }

  PlanResult result;
  result.rays_per_view = sensor.rays().size();
  Clock::time_point phase = Clock::now();
  // A model that keeps its snapshot has it counted with its session; else this plan makes one.
  if (request.memory != nullptr && !model.KeepsSnapshot()) {
    const std::uint64_t bytes = PartialModel::SnapshotBytesFor(model.config());
    VANTAGE_RETURN_IF_ERROR(request.memory->Reserve(
        bytes, "the plan's snapshot of the workspace (" + Mib(bytes) + ")"));
  }
  const WorkspaceGrid grid(model);
  VANTAGE_RETURN_IF_ERROR(PollStop(stop));
  VANTAGE_RETURN_IF_ERROR(ReserveWorkspaceWork(request, grid, synthesis, metric));
  StatusOr<std::unique_ptr<VisibilityEngine>> engine = MakeEngine(request.engine, grid, sensor);
  if (!engine.ok()) return engine.status();
  (*engine)->set_chunk_rays(request.chunk_rays);
  VANTAGE_RETURN_IF_ERROR(PollStop(stop));
  VANTAGE_RETURN_IF_ERROR(
      metric.Prepare(EvaluationContext{grid, sensor, model.config().band}, stop));
  result.timings.snapshot_ms = MillisecondsSince(phase);

  phase = Clock::now();
  const SynthesisContext synthesis_context{model, grid, sensor, robot,
                                           model.config().workspace.Center()};
  StatusOr<std::vector<ScoredView>> feasible =
      FeasibleCandidates(synthesis_context, synthesis, stop, &result.candidates);
  if (!feasible.ok()) return feasible.status();
  std::vector<ScoredView> scored = std::move(*feasible);
  result.feasible = static_cast<std::uint32_t>(scored.size());
  result.timings.synthesis_ms = MillisecondsSince(phase);
  VANTAGE_RETURN_IF_ERROR(PollStop(stop));
  phase = Clock::now();
  StatusOr<std::optional<internal::PlanNavigation>> navigation =
      internal::PrepareNavigation(robot, request, stop);
  if (!navigation.ok()) return navigation.status();
  if (*navigation) {
    VANTAGE_RETURN_IF_ERROR(
        internal::CostByPaths(**navigation, robot, request, stop, &scored, &result.unreachable));
    result.navigation_revision = (*navigation)->grid->map_revision();
    result.timings.navigation_ms = MillisecondsSince(phase);
  }
  // Two passes where they pay: the coarse pass over every candidate, the full one over `keep`.
  // Automatic for the best views alone by their scores: a set's views need not be the best alone,
  // and a motion cost would weigh more against a coarse pass's smaller scores.
  const std::size_t keep = std::size_t(std::max(request.shortlist, request.top_k));
  const bool automatic = request.coarse_stride == 0 &&
                         request.selection == Selection::kIndependent &&
                         request.motion_cost_weight == 0;
  if ((automatic || request.coarse_stride > 1) && scored.size() > keep) {
    result.coarse_stride = PlanCoarseStride(sensor.config(), request.coarse_stride,
                                            model.resolution(), MedianDistance(scored, grid));
  }
  VANTAGE_RETURN_IF_ERROR(
      CheckTracedRays(request, sensor.config(), scored.size(), result.coarse_stride, keep));
  // The coarse pass's rays and engine, made while the model may still be read.
  std::optional<Sensor> coarse_sensor;
  std::unique_ptr<VisibilityEngine> coarse_engine;
  if (result.coarse_stride > 1) {
    coarse_sensor.emplace(SubsampledSensor(sensor.config(), result.coarse_stride));
    StatusOr<std::unique_ptr<VisibilityEngine>> made =
        MakeEngine(request.engine, grid, *coarse_sensor);
    if (!made.ok()) return made.status();
    coarse_engine = std::move(*made);
    coarse_engine->set_chunk_rays(request.chunk_rays);
  }

  std::size_t max_voxels = 0;  // a thread's trace; 0: no limit
  if (request.memory != nullptr && !scored.empty()) {
    StatusOr<std::size_t> granted =
        ReserveTraces(*request.memory, grid, **engine, std::min(pool_.slots(), scored.size()));
    if (!granted.ok()) return granted.status();
    max_voxels = *granted;
  }

  // From here the plan reads its snapshots only (the fast engine's walk reads the grid's cells).
  if (request.model_released && request.engine == EngineKind::kFast) request.model_released();

  phase = Clock::now();
  {
    // Given back when the block ends, on each way out.
    const ScratchLease scratch(*this);
    for (internal::PlanScratch& slot : *scratch) slot.trace.max_voxels = max_voxels;
    const internal::Ranking ranking{pool_, grid,    metric, request, robot, navigation->has_value(),
                                    stop,  *scratch};
    if (coarse_engine) {
      VANTAGE_RETURN_IF_ERROR(internal::ShortlistViews(ranking, *coarse_sensor, *coarse_engine,
                                                       keep, &scored, &result.voxel_visits));
    }
    result.shortlisted = std::uint32_t(scored.size());
    // The distinct counts are wanted for the views returned only; when that is every view, they
    // are counted on the (full) pass instead of tracing the views again.
    const bool returns_all = std::size_t(request.top_k) >= scored.size();
    VANTAGE_RETURN_IF_ERROR(
        internal::RankViews(ranking, sensor, **engine, returns_all, &scored, &result.voxel_visits));
    if (request.selection == Selection::kGreedySet && request.top_k > 1 && scored.size() > 1) {
      VANTAGE_RETURN_IF_ERROR(internal::SelectGreedySet(grid, sensor, **engine, metric, request,
                                                        stop, (*scratch)[0], &scored));
    }
    if (request.selection == Selection::kSetCover && request.top_k > 1 && scored.size() > 1) {
      VANTAGE_RETURN_IF_ERROR(
          internal::SelectSetCover(grid, **engine, request, stop, (*scratch)[0], &scored));
    }
    if (scored.size() > std::size_t(request.top_k)) scored.resize(std::size_t(request.top_k));
    if (!returns_all) {
      VANTAGE_RETURN_IF_ERROR(
          internal::CountDistinctVoxels(pool_, grid, **engine, stop, *scratch, &scored));
    }
  }
  result.views = std::move(scored);
  // Costs between every two views (n^2 motion costs: 10 ms for 320 free-flyer views, a quarter of
  // such a plan), so up to 200 views: an order to visit more is not what a robot asks for.
  if (result.views.size() <= kMaxVisitingOrderViews) {
    result.visiting_order =
        VisitingOrder(robot, request.current_state, result.views, &result.visiting_cost);
  }
  result.timings.evaluation_ms = MillisecondsSince(phase);
  if (*navigation) {
    phase = Clock::now();
    VANTAGE_RETURN_IF_ERROR(internal::AddPaths(**navigation, robot, request, stop, &result));
    result.timings.paths_ms = MillisecondsSince(phase);
  }
  result.timings.total_ms = MillisecondsSince(start);
  return result;
}

}  // namespace vantage
