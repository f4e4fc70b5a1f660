// Scoring views: each view traced and scored on the pool a chunk of rays at a time, ranked (in one
// pass, or a coarse pass then a full one over the best), and the distinct voxel counts of the
// views a plan returns.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "planner_internal.h"

namespace vantage::internal {
namespace {

// Adds one chunk's ray counts to `stats`, and with `distinct` its voxels not seen in the view's
// earlier chunks per class (marks reset once per view: a pass with marks, so it is left for the
// views a plan returns).
void AddStats(const ViewTrace& chunk, bool distinct, VoxelMarks& marks, ViewStats* stats) {
  stats->rays += chunk.rays.size();
  stats->voxel_visits += chunk.voxels.size();
  for (const TracedRay& ray : chunk.rays) stats->rays_hit_occupied += ray.hit_occupied ? 1 : 0;
  if (!distinct) return;
  // Counted without branches: whether a voxel was seen before is a coin toss where rays overlap.
  std::uint64_t free = 0, unknown = 0, occupied = 0;
  for (const TracedVoxel& voxel : chunk.voxels) {
    const std::uint64_t fresh = marks.MarkCount(voxel.index);
    free += fresh & (voxel.voxel_class == VoxelClass::kFree ? 1u : 0u);
    unknown += fresh & (voxel.voxel_class == VoxelClass::kUnknown ? 1u : 0u);
    occupied += fresh & (voxel.voxel_class == VoxelClass::kOccupied ? 1u : 0u);
  }
  stats->free += free;
  stats->unknown += unknown;
  stats->occupied += occupied;
}

// The first reason a parallel loop stopped, kept once; later items see `stopped()` and skip.
class FirstStop {
 public:
  bool stopped() const { return stopped_.load(std::memory_order_relaxed); }
  // Keeps `status` if it is the first; false when `status` is OK (nothing stopped).
  bool Keep(Status status) {
    if (status.ok()) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!stopped_.exchange(true)) status_ = std::move(status);
    return true;
  }
  Status status() const { return status_; }

 private:
  std::atomic<bool> stopped_{false};
  std::mutex mutex_;
  Status status_;
};

}  // namespace

Status TraceStopStatus(const ViewTrace& trace, const StopCheck& stop) {
  if (trace.over_allowance) {
    return Status::ResourceExhausted(
               "a view's trace needs more than the plan's memory allowance of " +
               std::to_string((trace.max_voxels * sizeof(TracedVoxel) + 1023) >> 10) +
               " KiB per thread (the server's memory budget): use a smaller sensor (sensor.width, "
               "sensor.height), a coarser model or a smaller workspace")
        .WithSubject("plan:trace_memory");
  }
  return PollStop(stop);
}

Status ScoreViews(ThreadPool& pool, const WorkspaceGrid& grid, const Sensor& sensor,
                  const VisibilityEngine& engine, const Metric& metric, double min_overlap,
                  bool distinct_counts, const StopCheck& stop, std::vector<PlanScratch>& scratch,
                  std::vector<ScoredView>* views) {
  const EvaluationContext context{grid, sensor, grid.model().config().band};
  FirstStop first;
  pool.ParallelFor(views->size(), [&](std::size_t i, std::size_t slot) {
    if (first.stopped() || first.Keep(PollStop(stop))) return;
    PlanScratch& mine = scratch[slot];
    if (mine.metric_marks.size() != grid.size()) mine.metric_marks.Resize(grid.size());
    if (distinct_counts && mine.stats_marks.size() != grid.size()) {
      mine.stats_marks.Resize(grid.size());
    }
    ScoredView& scored = (*views)[i];
    // The view's rays a chunk at a time: counted, then scored, while the chunk is in cache.
    ViewStats stats;
    ScoreSums sums;
    mine.metric_marks.Reset();
    if (distinct_counts) mine.stats_marks.Reset();
    const bool traced = engine.TraceInChunks(
        scored.view.sensor_pose, &mine.trace, stop ? &stop : nullptr, [&](const ViewTrace& chunk) {
          AddStats(chunk, distinct_counts, mine.stats_marks, &stats);
          metric.Add(chunk, context, mine.metric_marks, sums);
        });
    if (!traced) {
      first.Keep(TraceStopStatus(mine.trace, stop));
      return;
    }
    scored.stats = stats;
    const double overlap =
        stats.rays == 0 ? 0.0 : double(stats.rays_hit_occupied) / double(stats.rays);
    if (min_overlap > 0 && overlap < min_overlap) {
      scored.overlap_rejected = true;
      scored.score = 0;
    } else {
      scored.score = metric.Total(sums);
    }
    if (!std::isfinite(scored.score)) {
      throw std::logic_error("metric returned a non-finite score");
    }
  });
  return first.status();
}

Status RankViews(const Ranking& ranking, const Sensor& sensor, const VisibilityEngine& engine,
                 bool distinct_counts, std::vector<ScoredView>* views,
                 std::uint64_t* voxel_visits) {
  const PlanRequest& request = ranking.request;
  VANTAGE_RETURN_IF_ERROR(ScoreViews(ranking.pool, ranking.grid, sensor, engine, ranking.metric,
                                     request.min_overlap, distinct_counts, ranking.stop,
                                     ranking.scratch, views));
  for (ScoredView& view : *views) {
    if (request.current_state && !ranking.costed_by_paths) {
      view.motion_cost = ranking.robot.MotionCost(*request.current_state, view.view.state);
    }
    view.utility = view.score - request.motion_cost_weight * view.motion_cost;
    *voxel_visits += view.stats.voxel_visits;
  }
  std::sort(views->begin(), views->end(), [](const ScoredView& a, const ScoredView& b) {
    if (a.utility != b.utility) return a.utility > b.utility;
    return a.candidate_index < b.candidate_index;
  });
  return Status::Ok();
}

Status ShortlistViews(const Ranking& ranking, const Sensor& coarse,
                      const VisibilityEngine& coarse_engine, std::size_t keep,
                      std::vector<ScoredView>* views, std::uint64_t* voxel_visits) {
  VANTAGE_RETURN_IF_ERROR(
      RankViews(ranking, coarse, coarse_engine, /*distinct_counts=*/false, views, voxel_visits));
  if (views->size() > keep) views->resize(keep);
  // The full pass scores them afresh: nothing of the coarse one is returned.
  for (ScoredView& view : *views) view.overlap_rejected = false;
  return Status::Ok();
}

Status CountDistinctVoxels(ThreadPool& pool, const WorkspaceGrid& grid,
                           const VisibilityEngine& engine, const StopCheck& stop,
                           std::vector<PlanScratch>& scratch, std::vector<ScoredView>* views) {
  FirstStop first;
  pool.ParallelFor(views->size(), [&](std::size_t i, std::size_t slot) {
    if (first.stopped()) return;
    PlanScratch& mine = scratch[slot];
    if (mine.stats_marks.size() != grid.size()) mine.stats_marks.Resize(grid.size());
    ScoredView& view = (*views)[i];
    ViewStats stats;
    mine.stats_marks.Reset();
    if (!engine.TraceInChunks(view.view.sensor_pose, &mine.trace, stop ? &stop : nullptr,
                              [&](const ViewTrace& chunk) {
                                AddStats(chunk, /*distinct=*/true, mine.stats_marks, &stats);
                              })) {
      first.Keep(TraceStopStatus(mine.trace, stop));
      return;
    }
    view.stats = stats;
  });
  return first.status();
}

}  // namespace vantage::internal
