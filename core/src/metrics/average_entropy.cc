// Average entropy (Delmerico 2018): mean entropy of the voxels on rays that end on an occupied
// voxel.
#include "vantage/registry.h"

namespace vantage {
namespace {

class AverageEntropyImpl final : public Metric {
 public:
  // The entropies' sum in sums.sum, their voxels in counts[0].
  void Add(const ViewTrace& trace, const EvaluationContext& context, VoxelMarks&,
           ScoreSums& sums) const override {
    const WorkspaceGrid& grid = context.grid;
    double sum = sums.sum;
    std::uint64_t voxels = sums.counts[0];
    for (const TracedRay& ray : trace.rays) {
      if (!ray.hit_occupied) continue;
      for (std::uint32_t i = ray.begin; i < ray.end; ++i) {
        sum += grid.Entropy(trace.voxels[i].index);
      }
      voxels += ray.end - ray.begin;
    }
    sums.sum = sum;
    sums.counts[0] = voxels;
  }
  double Total(const ScoreSums& sums) const override {
    return sums.counts[0] == 0 ? 0.0 : sums.sum / double(sums.counts[0]);
  }
};

}  // namespace

MetricInfo AverageEntropyMetric() {
  return {"average_entropy",
          "Delmerico 2018: mean entropy of the voxels on rays that end on an occupied voxel",
          {},
          [](const ParamValues&) { return std::make_unique<AverageEntropyImpl>(); }};
}

}  // namespace vantage
