// The planner: synthesis -> feasibility filter -> evaluation of every candidate (in parallel) ->
// ranking -> top k.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vantage/metric.h"
#include "vantage/navigation.h"
#include "vantage/parameters.h"
#include "vantage/partial_model.h"
#include "vantage/path.h"
#include "vantage/robot.h"
#include "vantage/sensor.h"
#include "vantage/synthesis.h"
#include "vantage/thread_pool.h"
#include "vantage/view.h"
#include "vantage/visibility.h"
#include "vantage/visiting_order.h"

namespace vantage {

class LinkBody;

namespace internal {
struct PlanScratch;
}

// How the top_k views are chosen.
enum class Selection {
  kIndependent,  // the k best views, each scored alone (they may see the same voxels)
  // One by one, each by its marginal gain given the voxels the views already chosen see: the
  // candidate's trace is scored with those voxels, where unknown, counted as known (see README
  // for each metric's rule). Lazy greedy: for a submodular metric (fig, vuv) within 1 - 1/e of
  // the best set. The views' scores are then their marginal gains.
  kGreedySet,
  // The k views that together see the most of what is unknown, as the metric counts it (fig:
  // the unknown voxels' entropy, each voxel once; vuv: the rays' first unknown voxels): a maximum
  // coverage problem, solved exactly (GLPK's branch and bound from the greedy solution, within
  // 2 s; then its best, never below the greedy set's). Only for fig and vuv.
  kSetCover,
};
const char* SelectionName(Selection selection);
StatusOr<Selection> SelectionFromName(const std::string& name);

// The memory a plan sets aside before it allocates its large buffers (a server's budgets); what it
// reserves stays reserved until the plan returns.
class PlanMemory {
 public:
  virtual ~PlanMemory() = default;
  // OK, or resource_exhausted saying which budget `bytes` more would pass; `what` names the buffer.
  virtual Status Reserve(std::uint64_t bytes, const std::string& what) = 0;
  // What could still be reserved now.
  virtual std::uint64_t Available() const = 0;
};

// What a plan without a strategy gets: the pair that needs the fewest views on the benchmark's
// objects (the README's method comparison).
inline constexpr char kDefaultSynthesis[] = "view_sphere";
inline constexpr char kDefaultMetric[] = "vuv";

// The candidates a two-pass plan traces with every ray (PlanRequest::shortlist).
inline constexpr int kDefaultShortlist = 16;

struct PlanRequest {
  std::string synthesis = kDefaultSynthesis;
  ParamMap synthesis_params;
  std::string metric = kDefaultMetric;
  ParamMap metric_params;
  int top_k = 10;  // in [1, 10000]
  EngineKind engine = EngineKind::kFast;
  // Utility = score - motion_cost_weight * MotionCost(current_state, candidate state).
  std::optional<RobotState> current_state;
  double motion_cost_weight = 0.0;  // >= 0; needs current_state when > 0
  // Registration constraint: a view whose rays hit known occupied voxels less often than this
  // fraction scores 0 and is flagged. 0 disables it.
  double min_overlap = 0.0;  // in [0, 1]
  // The work a plan may take: feasible candidates times the sensor's rays (with a coarse pass,
  // every candidate on its rays and the shortlist on every ray); more is resource_exhausted
  // before any view is traced. 0: no cap.
  std::uint64_t max_traced_rays = 0;
  // The rays a thread traces and scores at a time (whole image rows; 0: a whole view at once, as
  // before views were scored in chunks). Any value gives the same plan; only speed and memory
  // differ. For measurements.
  int chunk_rays = kChunkRays;
  // Plan on every ray_stride-th pixel of each image row and column: the same field of view with
  // fewer rays, so a large sensor ranks its candidates at a fraction of the cost (scores are those
  // of the rays traced). 1: every ray. 0: automatic, 1 up to kAutoPlanRays rays a view and past
  // them the least stride that brings a view within them. In [0, kMaxRayStride].
  int ray_stride = 0;
  // Two passes: every candidate is ranked first on every coarse_stride-th pixel of each row and
  // column of the rays the plan traces, then the best `shortlist` of them (at least top_k) are
  // traced with all those rays and ranked by their scores; the others are not returned. 1: one
  // pass, every candidate on every ray. 0: automatic (PlanCoarseStride) for an independent
  // selection without a motion cost on the sensor's own rays (no ray stride), else one pass; a
  // plan of no more feasible candidates than it would keep takes one pass too. In
  // [0, kMaxRayStride].
  int coarse_stride = 0;
  int shortlist = kDefaultShortlist;  // in [1, 10000]
  Selection selection = Selection::kIndependent;
  // Null: no budget. Otherwise the snapshot, the per-ray buffers and the traces are reserved here
  // first, and a view whose trace would pass its share stops the plan (resource_exhausted).
  PlanMemory* memory = nullptr;

  // Paths, for a session with a navigation map (navigation_map set by the session). Candidates
  // whose position the body may not take, or that no path reaches, are unreachable: left out of
  // the ranking (PlanResult::unreachable) unless include_unreachable. With current_state, the
  // motion cost is the length of the path the robot would fly.
  const PartialModel* navigation_map = nullptr;
  NavigationConfig navigation;
  std::optional<UnknownSpace> unknown_space;  // the request's policy; empty: navigation.unknown
  std::uint32_t paths = 0;  // the best `paths` views get a path from current_state (<= top_k)
  bool include_unreachable = false;
  PathPlanner path_planner = PathPlanner::kRrtConnect;
  // With current_state: paths along visiting_order (PlanResult::visiting_paths).
  bool visiting_paths = false;
  // An arm's links (set by the session with its navigation map): candidates are checked link by
  // link, and paths are joint-space paths.
  std::shared_ptr<const LinkBody> link_body;

  // Called once, on the planning thread, when the plan has read all it needs of the model and of
  // the navigation map: its candidates are made and checked, and it goes on with its snapshots
  // alone (the workspace's cells, which a scan copies before it writes to cells a snapshot holds,
  // and the navigation grid). A server releases the session's lock there, so that the session's
  // scans go on while the views are scored; the plan answers for the model as it was before.
  // Not called by the reference engine, which reads the tree to the end, nor by a plan that ends
  // before it scores.
  std::function<void()> model_released;
};

struct ScoredView {
  View view;
  double score = 0;    // the metric's value (0 if rejected by min_overlap)
  double utility = 0;  // what the ranking uses
  double motion_cost = 0;
  bool overlap_rejected = false;
  std::uint32_t candidate_index = 0;  // position among the synthesised candidates
  ViewStats stats;
  Reachability reachability = Reachability::kReachable;
  std::optional<Path> path;  // when asked for (PlanRequest::paths)
  std::string path_error;    // why no path came back though one was asked for
};

struct PlanTimings {
  double snapshot_ms = 0;
  double synthesis_ms = 0;
  double evaluation_ms = 0;
  double navigation_ms = 0;  // the navigation snapshot and the costing of every candidate
  double paths_ms = 0;       // the paths to the best views
  double total_ms = 0;
};

// The most views a plan orders for visiting (PlanResult::visiting_order).
inline constexpr std::size_t kMaxVisitingOrderViews = 200;

// The rays a view may have before an automatic ray stride (PlanRequest::ray_stride 0) thins them:
// 320x240. vantage-bench --ray-stride measured the bunny's rankings at 640x480: stride 2 kept the
// full ranking's best view in 6 of 6 plans at 1 cm and 96 % of the best gain on average at 5 mm;
// stride 4 (a 160x120 limit) kept 79 % there.
inline constexpr std::uint64_t kAutoPlanRays = 320 * 240;
inline constexpr int kMaxRayStride = 64;

// The stride a plan with `ray_stride` (PlanRequest's) traces `sensor` with: ray_stride itself, or
// for 0 the least stride whose sensor (SubsampledSensor) has at most kAutoPlanRays rays.
int PlanRayStride(const SensorConfig& sensor, int ray_stride);
// The sensor of every stride-th pixel of `sensor`'s rows and columns: the same field of view and
// depths, ceil(width / stride) x ceil(height / stride) rays.
SensorConfig SubsampledSensor(const SensorConfig& sensor, int stride);

// The automatic coarse pass (PlanRequest::coarse_stride 0): the largest of 1, 2 and 4 at which
// neighbouring coarse rays land at most kCoarseRaySpacing voxels apart at the candidates' distance
// from the workspace's centre, with at least kMinCoarseRays rays a view. vantage-bench
// --ray-stride measured it on the bunny: at the demo's settings (160x120, 1 cm, fitted sphere) a
// coarse stride of 4 with the best 16 kept the full ranking's best view in 5 of 6 plans and 99.9 %
// of its gain; vantage-sim compare over 27 objects needed 4.26 views to 95 % against 4.27.
inline constexpr double kCoarseRaySpacing = 2.0;
inline constexpr std::uint64_t kMinCoarseRays = 40 * 30;
// The coarse stride of a plan whose traced sensor is `traced`: coarse_stride itself, or for 0 the
// automatic one for candidates `distance` metres from the centre of a model of `resolution`.
int PlanCoarseStride(const SensorConfig& traced, int coarse_stride, double resolution,
                     double distance);

struct PlanResult {
  std::vector<ScoredView> views;  // best first: utility desc, then candidate index asc
  int ray_stride = 1;             // of the rays traced (PlanRequest::ray_stride)
  // The coarse pass's stride over those rays (1: none), and the candidates it kept for the full
  // pass (every feasible, reachable one without it).
  int coarse_stride = 1;
  std::uint32_t shortlisted = 0;
  std::uint64_t rays_per_view = 0;  // the rays traced per view
  std::uint32_t candidates = 0;     // synthesised
  std::uint32_t feasible = 0;       // after the feasibility filter
  std::uint64_t voxel_visits = 0;
  PlanTimings timings;
  // The views in an order to visit them that keeps the robot's motion cost low: indices into
  // `views`, from the current state (or the first view) by nearest neighbour, then 2-opt; empty
  // beyond kMaxVisitingOrderViews views.
  std::vector<std::uint32_t> visiting_order;
  double visiting_cost = 0;  // the robot's motion cost along that order
  // Candidates the robot cannot get to (with their reasons), unless the request ranked them.
  std::vector<ScoredView> unreachable;
  std::uint64_t navigation_revision = 0;  // the navigation map's scans the plan saw
  // With PlanRequest::visiting_paths: from the current state to visiting_order's first view, then
  // from view to view; they stop at the first leg that could not be planned, and
  // visiting_paths_error says why.
  std::vector<Path> visiting_paths;
  std::string visiting_paths_error;
};

class Planner {
 public:
  // pool may be shared with other planners; it must outlive the planner.
  explicit Planner(ThreadPool& pool);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  // failed_precondition before any scan; invalid_argument for bad names, parameters or request
  // fields (named); cancelled / deadline_exceeded when `stop` says so.
  StatusOr<PlanResult> Plan(const PartialModel& model, const Sensor& sensor, const Robot& robot,
                            const PlanRequest& request, const StopCheck& stop = {}) const;
  // The same with strategy instances of the caller's (request.synthesis and request.metric and
  // their parameters are not read): a metric or synthesis method that is not registered, or one
  // set up by hand. The metric is prepared for this model first.
  StatusOr<PlanResult> Plan(const PartialModel& model, const Sensor& sensor, const Robot& robot,
                            const PlanRequest& request, const SynthesisMethod& synthesis,
                            Metric& metric, const StopCheck& stop = {}) const;

  // Scores client-supplied views (sensor poses) with a metric, in the given order. Infeasible
  // views are scored too; `feasible` says which passed the filter. `model_released`, when given,
  // is called as PlanRequest::model_released is: once the views are checked and the metric is
  // prepared, the fast engine goes on with its snapshot alone (the reference engine never calls
  // it).
  struct Evaluation {
    std::vector<ScoredView> views;
    std::vector<bool> feasible;
    std::uint64_t voxel_visits = 0;
  };
  StatusOr<Evaluation> Evaluate(const PartialModel& model, const Sensor& sensor, const Robot& robot,
                                const std::vector<Pose>& sensor_poses, const std::string& metric,
                                const ParamMap& metric_params, EngineKind engine,
                                const StopCheck& stop = {},
                                const std::function<void()>& model_released = {}) const;
  StatusOr<Evaluation> Evaluate(const PartialModel& model, const Sensor& sensor, const Robot& robot,
                                const std::vector<Pose>& sensor_poses, Metric& metric,
                                EngineKind engine, const StopCheck& stop = {},
                                const std::function<void()>& model_released = {}) const;
  // The same for views given as robot states or sensor poses: a view with a state (checked with
  // the robot's ValidateState) is scored where that state puts the sensor; one without gets a
  // state from StateForSensorPose(sensor_pose).
  StatusOr<Evaluation> Evaluate(const PartialModel& model, const Sensor& sensor, const Robot& robot,
                                std::vector<View> views, const std::string& metric,
                                const ParamMap& metric_params, EngineKind engine,
                                const StopCheck& stop = {},
                                const std::function<void()>& model_released = {}) const;
  StatusOr<Evaluation> Evaluate(const PartialModel& model, const Sensor& sensor, const Robot& robot,
                                std::vector<View> views, Metric& metric, EngineKind engine,
                                const StopCheck& stop = {},
                                const std::function<void()>& model_released = {}) const;

  // Frees the buffers kept from plan to plan, the ray walks' too (a server with no sessions left).
  void ReleaseScratch() const;

 private:
  // Each thread slot's trace and marks, kept from plan to plan (as many sets as plans run at once,
  // up to 512 MiB a set): a plan then reuses buffers that are already the right size and whose
  // pages are mapped.
  using Scratch = std::vector<internal::PlanScratch>;
  std::unique_ptr<Scratch> TakeScratch() const;
  void GiveBack(std::unique_ptr<Scratch> scratch) const;
  class ScratchLease;  // TakeScratch, and GiveBack at the end of a scope (planner_internal.h)

  ThreadPool& pool_;
  mutable std::mutex scratch_mutex_;
  mutable std::vector<std::unique_ptr<Scratch>> free_scratch_;
};

// The feasibility filter: the robot can reach the pose within its limits, and the view origin is
// not inside occupied space, nor inside unknown space within the workspace.
bool IsFeasibleView(const PartialModel& model, const Robot& robot, const View& view);

}  // namespace vantage
