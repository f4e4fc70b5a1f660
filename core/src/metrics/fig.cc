// Frustum information gain: entropy of the unknown voxels any ray touches, each voxel once.
#include "vantage/registry.h"

namespace vantage {
namespace {

class FigMetricImpl final : public Metric {
 public:
  double Score(const ViewTrace& trace, const EvaluationContext& context,
               VoxelMarks& marks) const override {
    const WorkspaceGrid& grid = context.grid;
    double sum = 0;
    for (const TracedVoxel& voxel : trace.voxels) {
      if (voxel.voxel_class == VoxelClass::kUnknown && marks.Mark(voxel.index)) {
        sum += grid.Entropy(voxel.index);
      }
    }
    return sum;
  }
};

}  // namespace

MetricInfo FigMetric() {
  return {"fig",
          "frustum information gain: entropy of unknown voxels in the frustum, each once",
          {},
          [](const ParamValues&) { return std::make_unique<FigMetricImpl>(); }};
}

}  // namespace vantage
