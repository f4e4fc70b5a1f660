// The greedy set of views (Selection::kGreedySet), chosen one by one by marginal gain.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <utility>
#include <vector>

#include "planner_internal.h"

namespace vantage::internal {

Status SelectGreedySet(const WorkspaceGrid& grid, const Sensor& sensor,
                       const VisibilityEngine& engine, const Metric& metric,
                       const PlanRequest& request, const StopCheck& stop, PlanScratch& scratch,
                       std::vector<ScoredView>* scored) {
  const EvaluationContext context{grid, sensor, grid.model().config().band};
  if (scratch.metric_marks.size() != grid.size()) scratch.metric_marks.Resize(grid.size());
  std::vector<std::uint8_t> seen(grid.size(), 0);
  // The view's rays a chunk at a time, each handed to `consume`.
  auto trace = [&](const ScoredView& view, const std::function<void(ViewTrace&)>& consume) {
    return engine.TraceInChunks(view.view.sensor_pose, &scratch.trace, stop ? &stop : nullptr,
                                consume)
               ? Status::Ok()
               : TraceStopStatus(scratch.trace, stop);
  };
  auto take = [&](ScoredView view, std::vector<ScoredView>* chosen) {
    VANTAGE_RETURN_IF_ERROR(trace(view, [&](ViewTrace& chunk) {
      for (const TracedVoxel& voxel : chunk.voxels) {
        if (voxel.voxel_class == VoxelClass::kUnknown) seen[voxel.index] = 1;
      }
    }));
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
      // A view that adds nothing now never will (marginal gains only shrink as the set grows):
      // it leaves the candidates, so the set holds only views with a gain and ends, shorter than
      // k, where the gain runs out; a robot never flies to a view for nothing.
      if (!(rest[best].score > 0)) {
        rest.erase(rest.begin() + long(best));
        fresh.erase(fresh.begin() + long(best));
        continue;
      }
      VANTAGE_RETURN_IF_ERROR(take(std::move(rest[best]), &chosen));
      rest.erase(rest.begin() + long(best));
      fresh.erase(fresh.begin() + long(best));
      std::fill(fresh.begin(), fresh.end(), false);
      continue;
    }
    // Its gain given the chosen views: the voxels they see, where unknown, count as known.
    ScoredView& view = rest[best];
    if (!view.overlap_rejected) {
      ScoreSums sums;
      scratch.metric_marks.Reset();
      VANTAGE_RETURN_IF_ERROR(trace(view, [&](ViewTrace& chunk) {
        for (TracedVoxel& voxel : chunk.voxels) {
          if (voxel.voxel_class == VoxelClass::kUnknown && seen[voxel.index] != 0) {
            voxel.voxel_class = VoxelClass::kFree;
          }
        }
        metric.Add(chunk, context, scratch.metric_marks, sums);
      }));
      view.score = metric.Total(sums);
      if (!std::isfinite(view.score)) throw std::logic_error("metric returned a non-finite score");
    }
    view.utility = view.score - request.motion_cost_weight * view.motion_cost;
    fresh[best] = true;
  }
  *scored = std::move(chosen);
  return Status::Ok();
}

}  // namespace vantage::internal
