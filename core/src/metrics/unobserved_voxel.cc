// Unobserved voxel (Delmerico 2018): unknown voxels on the rays, weighted by their visibility.
#include "vantage/registry.h"

namespace vantage {
namespace {

class UnobservedVoxelImpl final : public Metric {
 public:
  double Score(const ViewTrace& trace, const EvaluationContext& context,
               VoxelMarks&) const override {
    const WorkspaceGrid& grid = context.grid;
    double sum = 0;
    for (const TracedRay& ray : trace.rays) {
      // A sum per ray, without branches, so that consecutive rays' chains overlap.
      double visibility = 1.0;
      double ray_sum = 0;
      for (std::uint32_t i = ray.begin; i < ray.end; ++i) {
        const TracedVoxel& voxel = trace.voxels[i];
        ray_sum += visibility * (voxel.voxel_class == VoxelClass::kUnknown ? 1.0 : 0.0);
        visibility *= 1.0 - grid.Probability(voxel.index);
      }
      sum += ray_sum;
    }
    return sum;
  }
};

}  // namespace

MetricInfo UnobservedVoxelMetric() {
  return {"unobserved_voxel",
          "Delmerico 2018: visibility-weighted count of unknown voxels",
          {},
          [](const ParamValues&) { return std::make_unique<UnobservedVoxelImpl>(); }};
}

}  // namespace vantage
