// Evaluation metrics score one candidate view from its trace over a read-only model snapshot.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "vantage/sensor.h"
#include "vantage/visibility.h"
#include "vantage/workspace_grid.h"

namespace vantage {

// Per-view de-duplication of voxels without a hash set: a cell counts as marked when it holds
// the current epoch. One per worker thread, sized to the grid. A byte a cell, so that the marks of
// a grid stay in cache beside the grid's own arrays; the bytes are cleared once every 255 views.
class VoxelMarks {
 public:
  explicit VoxelMarks(std::uint32_t size = 0) : marks_(size, 0) {}
  std::uint32_t size() const { return static_cast<std::uint32_t>(marks_.size()); }
  void Resize(std::uint32_t size) {
    marks_.assign(size, 0);
    epoch_ = 0;
  }
  // Starts a new set: nothing is marked.
  void Reset() {
    if (++epoch_ == 0) {  // wrapped: clear for real
      std::fill(marks_.begin(), marks_.end(), 0);
      epoch_ = 1;
    }
  }
  // Marks `index`; true if it was not marked yet.
  bool Mark(std::uint32_t index) {
    if (marks_[index] == epoch_) return false;
    marks_[index] = epoch_;
    return true;
  }
  // Mark without a branch, for loops where whether a voxel was seen is a coin toss (overlapping
  // rays) that a branch would mispredict: 1 if `index` was not marked yet, else 0.
  std::uint32_t MarkCount(std::uint32_t index) {
    std::uint8_t& mark = marks_[index];
    const std::uint32_t fresh = mark != epoch_ ? 1u : 0u;
    mark = epoch_;
    return fresh;
  }

 private:
  std::vector<std::uint8_t> marks_;
  std::uint8_t epoch_ = 0;
};

struct EvaluationContext {
  const WorkspaceGrid& grid;
  const Sensor& sensor;
  const OccupancyBand& band;
};

class Metric {
 public:
  virtual ~Metric() = default;
  // Once per plan request, before any Score: per-model work (a distance transform) goes here.
  virtual Status Prepare(const EvaluationContext& context, const StopCheck& stop) {
    (void)context, (void)stop;
    return Status::Ok();
  }
  // The view's score (finite, 0 when it sees nothing). Called concurrently from several
  // threads; `marks` belongs to the calling thread.
  virtual double Score(const ViewTrace& trace, const EvaluationContext& context,
                       VoxelMarks& marks) const = 0;
};

// The sum of term(0) ... term(n - 1), in order, into four partial sums (term i into sum i % 4),
// added as (s0 + s1) + (s2 + s3): four chains of additions that overlap, where one would wait on
// each addition's latency. The result depends on the terms and their order alone, so traces that
// are equal voxel for voxel score alike.
template <typename Term>
double SumInFourChains(std::size_t n, Term&& term) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += term(i);
    s1 += term(i + 1);
    s2 += term(i + 2);
    s3 += term(i + 3);
  }
  if (i < n) s0 += term(i++);
  if (i < n) s1 += term(i++);
  if (i < n) s2 += term(i++);
  return (s0 + s1) + (s2 + s3);
}

// Calls fn(voxel, visibility) for the voxels [begin, end) of `trace` in ray order, visibility being
// P_vis of the voxel: the product of (1 - p) over the voxels before it, from `begin` on.
template <typename Fn>
void ForEachWithVisibility(const ViewTrace& trace, const WorkspaceGrid& grid, std::uint32_t begin,
                           std::uint32_t end, Fn&& fn) {
  double visibility = 1.0;
  for (std::uint32_t i = begin; i < end; ++i) {
    const TracedVoxel& voxel = trace.voxels[i];
    fn(voxel, visibility);
    visibility *= 1.0 - grid.Probability(voxel.index);
  }
}

// The visibility-weighted metrics' sum (Delmerico 2018): over rays, in order, of the sum over the
// ray's voxels of P_vis(x) * term(x). A sum per ray, so that consecutive rays' chains overlap.
template <typename Term>
double VisibilityWeightedSum(const ViewTrace& trace, const WorkspaceGrid& grid, Term&& term) {
  double sum = 0;
  for (const TracedRay& ray : trace.rays) {
    double ray_sum = 0;
    ForEachWithVisibility(
        trace, grid, ray.begin, ray.end,
        [&](const TracedVoxel& voxel, double visibility) { ray_sum += visibility * term(voxel); });
    sum += ray_sum;
  }
  return sum;
}

// H(p) = -p ln p - (1-p) ln(1-p), 0 at p = 0 and p = 1.
double Entropy(double probability);

}  // namespace vantage
