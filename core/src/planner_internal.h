// What the planner's files (planner.cc, view_scoring.cc, greedy_set.cc, evaluate.cc) share: each
// thread slot's scratch, the lease that hands a plan its set, and the scoring steps.
#pragma once

#include <exception>
#include <memory>
#include <utility>
#include <vector>

#include "vantage/metric.h"
#include "vantage/planner.h"
#include "vantage/robot.h"
#include "vantage/sensor.h"
#include "vantage/status.h"
#include "vantage/thread_pool.h"
#include "vantage/visibility.h"
#include "vantage/workspace_grid.h"

namespace vantage {
namespace internal {

// A cache line (or more) to itself: the threads write their own scratch's vectors as they go.
struct alignas(64) PlanScratch {
  ViewTrace trace;
  VoxelMarks metric_marks;
  VoxelMarks stats_marks;
};

// Why a trace stopped: the plan's memory allowance (resource_exhausted) or the stop check.
Status TraceStopStatus(const ViewTrace& trace, const StopCheck& stop);

// Traces and scores every view on the pool. The views' slots are filled in place; the first stop
// status seen ends the loop early.
Status ScoreViews(ThreadPool& pool, const WorkspaceGrid& grid, const Sensor& sensor,
                  const VisibilityEngine& engine, const Metric& metric, double min_overlap,
                  bool distinct_counts, const StopCheck& stop, std::vector<PlanScratch>& scratch,
                  std::vector<ScoredView>* views);

// What ranking a plan's views needs besides the rays it traces them with.
struct Ranking {
  ThreadPool& pool;
  const WorkspaceGrid& grid;
  const Metric& metric;
  const PlanRequest& request;
  const Robot& robot;
  bool costed_by_paths;  // motion costs already set from the navigation map's paths
  const StopCheck& stop;
  std::vector<PlanScratch>& scratch;
};

// Scores `views` on `sensor`'s rays (ScoreViews), sets their motion costs and utilities, sorts them
// best first (utility, then candidate index) and adds their voxel visits to `voxel_visits`.
Status RankViews(const Ranking& ranking, const Sensor& sensor, const VisibilityEngine& engine,
                 bool distinct_counts, std::vector<ScoredView>* views, std::uint64_t* voxel_visits);

// The coarse pass of a two-pass plan: `views` ranked on the coarse sensor's rays (the plan's
// sensor, thinned) and cut to their best `keep`.
Status ShortlistViews(const Ranking& ranking, const Sensor& coarse,
                      const VisibilityEngine& coarse_engine, std::size_t keep,
                      std::vector<ScoredView>* views, std::uint64_t* voxel_visits);

// The distinct voxel counts of the views a plan returns, traced again on the pool.
Status CountDistinctVoxels(ThreadPool& pool, const WorkspaceGrid& grid,
                           const VisibilityEngine& engine, const StopCheck& stop,
                           std::vector<PlanScratch>& scratch, std::vector<ScoredView>* views);

// The greedy set (Selection::kGreedySet), lazily: `scored` (sorted best first, scored alone) is
// left holding the views chosen, in the order chosen, each with its marginal score. A candidate's
// last marginal utility bounds its next (for a submodular metric), so only the candidate with the
// best bound is scored again, and it is taken once its fresh value is still the best.
Status SelectGreedySet(const WorkspaceGrid& grid, const Sensor& sensor,
                       const VisibilityEngine& engine, const Metric& metric,
                       const PlanRequest& request, const StopCheck& stop, PlanScratch& scratch,
                       std::vector<ScoredView>* scored);

// The set cover (Selection::kSetCover) of fig's or vuv's voxels: `scored` (sorted best first,
// scored alone) is left holding the top_k views that together see the most, each with its
// marginal score (largest first), found exactly by GLPK within kSetCoverTimeLimitSeconds among the
// best kMaxSetCoverCandidates views with a gain (else the greedy set over them).
inline constexpr std::size_t kMaxSetCoverCandidates = 256;
inline constexpr double kSetCoverTimeLimitSeconds = 2.0;
Status SelectSetCover(const WorkspaceGrid& grid, const VisibilityEngine& engine,
                      const PlanRequest& request, const StopCheck& stop, PlanScratch& scratch,
                      std::vector<ScoredView>* scored);

}  // namespace internal

// A scratch set taken from the planner (TakeScratch) for as long as the lease lives, and given
// back (GiveBack) when it ends by any return. As the hand-written exits did, a set is not given
// back while an exception unwinds (GiveBack may allocate), and what GiveBack throws reaches the
// caller.
class Planner::ScratchLease {
 public:
  explicit ScratchLease(const Planner& planner)
      : planner_(planner), scratch_(planner.TakeScratch()) {}
  ~ScratchLease() noexcept(false) {
    if (std::uncaught_exceptions() == exceptions_) planner_.GiveBack(std::move(scratch_));
  }
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;

  Scratch& operator*() const { return *scratch_; }

 private:
  const Planner& planner_;
  std::unique_ptr<Scratch> scratch_;
  const int exceptions_ = std::uncaught_exceptions();
};

}  // namespace vantage
