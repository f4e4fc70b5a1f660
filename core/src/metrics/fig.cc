// Frustum information gain: entropy of the unknown voxels any ray touches, each voxel once.
#include "vantage/registry.h"

namespace vantage {
namespace {

class FigMetricImpl final : public Metric {
 public:
  double Score(const ViewTrace& trace, const EvaluationContext&, VoxelMarks& marks) const override {
    double sum = 0;
    for (const TracedVoxel& voxel : trace.voxels) {
      if (voxel.voxel_class == VoxelClass::kUnknown && marks.Mark(voxel.index)) {
        sum += Entropy(voxel.probability);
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
