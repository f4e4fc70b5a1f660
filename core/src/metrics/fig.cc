// Frustum information gain: entropy of the unknown voxels any ray touches, each voxel once.
#include "vantage/registry.h"

namespace vantage {
namespace {

class FigMetricImpl final : public Metric {
 public:
  void Add(const ViewTrace& trace, const EvaluationContext& context, VoxelMarks& marks,
           ScoreSums& sums) const override {
    const WorkspaceGrid& grid = context.grid;
    // Only unknown voxels are marked and looked up (a voxel has one class in a view): the known
    // ones, most of a later view's, add 0 and touch no memory.
    const TracedVoxel* voxels = trace.voxels.data();
    AddInFourChains(sums, trace.voxels.size(), [&](std::size_t i) {
      const TracedVoxel& voxel = voxels[i];
      if (voxel.voxel_class != VoxelClass::kUnknown) return 0.0;
      return grid.Entropy(voxel.index) * double(marks.MarkCount(voxel.index));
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
