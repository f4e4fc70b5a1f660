// Occlusion aware (Delmerico 2018): entropy of every traversed voxel weighted by its visibility.
#include "vantage/registry.h"

namespace vantage {
namespace {

class OcclusionAwareImpl final : public Metric {
 public:
  double Score(const ViewTrace& trace, const EvaluationContext& context,
               VoxelMarks&) const override {
    const WorkspaceGrid& grid = context.grid;
    double sum = 0;
    for (const TracedRay& ray : trace.rays) {
      double visibility = 1.0;  // product of (1 - p) over the voxels before
      double ray_sum = 0;       // a sum per ray, so that consecutive rays' chains overlap
      for (std::uint32_t i = ray.begin; i < ray.end; ++i) {
        const TracedVoxel& voxel = trace.voxels[i];
        ray_sum += visibility * grid.Entropy(voxel.index);
        visibility *= 1.0 - grid.Probability(voxel.index);
      }
      sum += ray_sum;
    }
    return sum;
  }
};

}  // namespace

MetricInfo OcclusionAwareMetric() {
  return {"occlusion_aware",
          "Delmerico 2018: sum of visibility-weighted entropy over rays",
          {},
          [](const ParamValues&) { return std::make_unique<OcclusionAwareImpl>(); }};
}

}  // namespace vantage
