// Average entropy (Delmerico 2018): mean entropy of the voxels on rays that end on an occupied
// voxel.
#include "vantage/registry.h"

namespace vantage {
namespace {

class AverageEntropyImpl final : public Metric {
 public:
  double Score(const ViewTrace& trace, const EvaluationContext& context,
               VoxelMarks&) const override {
    const WorkspaceGrid& grid = context.grid;
    double sum = 0;
    std::uint64_t voxels = 0;
    for (const TracedRay& ray : trace.rays) {
      if (!ray.hit_occupied) continue;
      for (std::uint32_t i = ray.begin; i < ray.end; ++i) {
        sum += grid.Entropy(trace.voxels[i].index);
      }
      voxels += ray.end - ray.begin;
    }
    return voxels == 0 ? 0.0 : sum / double(voxels);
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
