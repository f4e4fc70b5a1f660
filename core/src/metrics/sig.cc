// Scan information gain: entropy of unknown voxels summed per ray, a voxel once per ray touching
// it.
#include "vantage/registry.h"

namespace vantage {
namespace {

class SigMetricImpl final : public Metric {
 public:
  void Add(const ViewTrace& trace, const EvaluationContext& context, VoxelMarks&,
           ScoreSums& sums) const override {
    const WorkspaceGrid& grid = context.grid;
    // Every voxel adds its entropy times 0 or 1: no branch to mispredict.
    const TracedVoxel* voxels = trace.voxels.data();
    AddInFourChains(sums, trace.voxels.size(), [&](std::size_t i) {
      const TracedVoxel& voxel = voxels[i];
      return grid.Entropy(voxel.index) * (voxel.voxel_class == VoxelClass::kUnknown ? 1.0 : 0.0);
    });
  }
  double Total(const ScoreSums& sums) const override { return FourChainTotal(sums); }
};

}  // namespace

MetricInfo SigMetric() {
  return {"sig",
          "scan information gain: entropy of unknown voxels per ray, each touch counts",
          {},
          [](const ParamValues&) { return std::make_unique<SigMetricImpl>(); }};
}

}  // namespace vantage
