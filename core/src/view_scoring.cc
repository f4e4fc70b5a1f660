// Scoring views: each view traced and scored on the pool, and the distinct voxel counts of the
// views a plan returns.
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
    engine.Trace(scored.view.sensor_pose, &mine.trace, stop ? &stop : nullptr);
    if (mine.trace.stopped) {
      first.Keep(TraceStopStatus(mine.trace, stop));
      return;
    }
    scored.stats = ComputeStats(mine.trace, distinct_counts, mine.stats_marks);
    // A large view's scoring takes a while: the stop is polled between its steps too.
    if (first.Keep(PollStop(stop))) return;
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
  return first.status();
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
    engine.Trace(view.view.sensor_pose, &mine.trace, stop ? &stop : nullptr);
    if (mine.trace.stopped) {
      first.Keep(TraceStopStatus(mine.trace, stop));
      return;
    }
    view.stats = ComputeStats(mine.trace, /*distinct=*/true, mine.stats_marks);
  });
  return first.status();
}

}  // namespace vantage::internal
