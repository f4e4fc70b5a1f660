// Scan information gain: entropy of unknown voxels summed per ray, a voxel once per ray touching
// it.
#include "vantage/registry.h"

namespace vantage {
namespace {

class SigMetricImpl final : public Metric {
 public:
  double Score(const ViewTrace& trace, const EvaluationContext& context,
               VoxelMarks&) const override {
    const WorkspaceGrid& grid = context.grid;
    double sum = 0;
    for (const TracedVoxel& voxel : trace.voxels) {
      if (voxel.voxel_class == VoxelClass::kUnknown) sum += grid.Entropy(voxel.index);
    }
    return sum;
  }
};

}  // namespace

MetricInfo SigMetric() {
  return {"sig",
          "scan information gain: entropy of unknown voxels per ray, each touch counts",
          {},
          [](const ParamValues&) { return std::make_unique<SigMetricImpl>(); }};
}

}  // namespace vantage
