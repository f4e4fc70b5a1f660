// Unobserved voxel (Delmerico 2018): unknown voxels on the rays, weighted by their visibility.
#include "vantage/registry.h"

namespace vantage {
namespace {

class UnobservedVoxelImpl final : public Metric {
 public:
  void Add(const ViewTrace& trace, const EvaluationContext& context, VoxelMarks&,
           ScoreSums& sums) const override {
    // Without a branch on the class.
    AddVisibilityWeighted(trace, context.grid, sums, [](const TracedVoxel& voxel) {
      return voxel.voxel_class == VoxelClass::kUnknown ? 1.0 : 0.0;
    });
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
