// Occlusion aware (Delmerico 2018): entropy of every traversed voxel weighted by its visibility.
#include "vantage/registry.h"

namespace vantage {
namespace {

class OcclusionAwareImpl final : public Metric {
 public:
  void Add(const ViewTrace& trace, const EvaluationContext& context, VoxelMarks&,
           ScoreSums& sums) const override {
    const WorkspaceGrid& grid = context.grid;
    AddVisibilityWeighted(trace, grid, sums,
                          [&](const TracedVoxel& voxel) { return grid.Entropy(voxel.index); });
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
