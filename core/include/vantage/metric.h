// Evaluation metrics score one candidate view from its trace over a read-only model snapshot, a
// chunk of its rays at a time.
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

// A view's running totals while its rays arrive a chunk at a time (Metric::Add), made into its
// score by Metric::Total. Which fields a metric uses, and for what, is its own business; they start
// at zero for every view.
struct ScoreSums {
  double chains[4] = {0, 0, 0, 0};  // AddInFourChains' partial sums
  std::uint64_t terms = 0;          // the terms added to the chains so far
  double sum = 0;
  std::uint64_t counts[2] = {0, 0};
  std::uint64_t rays = 0;
};

class Metric {
 public:
  virtual ~Metric() = default;
  // Once per plan request, before any Add: per-model work (a distance transform) goes here.
  virtual Status Prepare(const EvaluationContext& context, const StopCheck& stop) {
    (void)context, (void)stop;
    return Status::Ok();
  }
  // What Prepare allocates in proportion to the workspace, reserved in the plan's memory budget
  // before it runs; 0 when it allocates nothing of the kind.
  virtual std::uint64_t WorkspaceBytes(const WorkspaceGrid& grid) const {
    (void)grid;
    return 0;
  }
  // Adds the rays of `chunk`, the view's next rays in sensor order, to `sums`. A view's chunks come
  // one after the other on one thread, so that a score never waits for a whole trace in memory;
  // `marks` is that thread's, reset once per view: a voxel marked in one chunk stays marked in the
  // next. Called concurrently for different views from several threads.
  virtual void Add(const ViewTrace& chunk, const EvaluationContext& context, VoxelMarks& marks,
                   ScoreSums& sums) const = 0;
  // The view's score from its sums once every chunk is added (finite, 0 when it sees nothing).
  // By default `sums.sum`.
  virtual double Total(const ScoreSums& sums) const { return sums.sum; }
  // The score of a view traced whole: Add once, then Total. Equal to any chunking's, exactly.
  double Score(const ViewTrace& trace, const EvaluationContext& context, VoxelMarks& marks) const {
    ScoreSums sums;
    Add(trace, context, marks, sums);
    return Total(sums);
  }
};

// Adds term(0) ... term(n - 1), in order, to four partial sums continued across chunks: the
// view's k-th term goes into chains[k % 4]. Four chains of additions overlap, where one would wait
// on each addition's latency; FourChainTotal adds them as (c0 + c1) + (c2 + c3). The result
// depends on the terms and their order alone, not on where the chunks split, so traces that are
// equal voxel for voxel score alike however they are cut.
template <typename Term>
void AddInFourChains(ScoreSums& sums, std::size_t n, Term&& term) {
  double s[4] = {sums.chains[0], sums.chains[1], sums.chains[2], sums.chains[3]};
  const std::size_t offset = std::size_t(sums.terms % 4);
  std::size_t i = 0;
  for (; i < n && (offset + i) % 4 != 0; ++i) s[(offset + i) % 4] += term(i);
  double s0 = s[0], s1 = s[1], s2 = s[2], s3 = s[3];
  for (; i + 4 <= n; i += 4) {
    s0 += term(i);
    s1 += term(i + 1);
    s2 += term(i + 2);
    s3 += term(i + 3);
  }
  s[0] = s0, s[1] = s1, s[2] = s2, s[3] = s3;
  for (; i < n; ++i) s[(offset + i) % 4] += term(i);
  for (int chain = 0; chain < 4; ++chain) sums.chains[chain] = s[chain];
  sums.terms += n;
}

inline double FourChainTotal(const ScoreSums& sums) {
  return (sums.chains[0] + sums.chains[1]) + (sums.chains[2] + sums.chains[3]);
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

// The visibility-weighted metrics' sum (Delmerico 2018), into sums.sum: over rays, in order, of
// the sum over the ray's voxels of P_vis(x) * term(x). A sum per ray, so that consecutive rays'
// chains overlap; a ray never spans two chunks.
template <typename Term>
void AddVisibilityWeighted(const ViewTrace& chunk, const WorkspaceGrid& grid, ScoreSums& sums,
                           Term&& term) {
  double sum = sums.sum;
  for (const TracedRay& ray : chunk.rays) {
    double ray_sum = 0;
    ForEachWithVisibility(
        chunk, grid, ray.begin, ray.end,
        [&](const TracedVoxel& voxel, double visibility) { ray_sum += visibility * term(voxel); });
    sum += ray_sum;
  }
  sums.sum = sum;
}

// H(p) = -p ln p - (1-p) ln(1-p), 0 at p = 0 and p = 1.
double Entropy(double probability);

}  // namespace vantage
