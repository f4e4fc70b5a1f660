// Frustum information gain: entropy of the unknown voxels any ray touches, each voxel once.
#include "vantage/registry.h"

namespace vantage {
namespace {

class FigMetricImpl final : public Metric {
 public:
  void Add(const ViewTrace& trace, const EvaluationContext& context, VoxelMarks& marks,
           ScoreSums& sums) const override {
    const WorkspaceGrid& grid = context.grid;
    // Every voxel is marked, whatever its class (it has one), and adds its entropy times 0 or 1:
    // a loop without branches.
    const TracedVoxel* voxels = trace.voxels.data();
    AddInFourChains(sums, trace.voxels.size(), [&](std::size_t i) {
      const TracedVoxel& voxel = voxels[i];
      const std::uint32_t counts =
          marks.MarkCount(voxel.index) & (voxel.voxel_class == VoxelClass::kUnknown ? 1u : 0u);
      return grid.Entropy(voxel.index) * double(counts);
    });
  }
  double Total(const ScoreSums& sums) const override { return FourChainTotal(sums); }
};

}  // namespace

MetricInfo FigMetric() {
  return {"fig",
          "frustum information gain: entropy of unknown voxels in the frustum, each once",
          {},
          [](const ParamValues&) { return std::make_unique<FigMetricImpl>(); }};
}

}  // namespace vantage
