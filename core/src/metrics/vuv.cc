// Visible unknown voxels: distinct unknown voxels that are the first unknown voxel on some ray.
#include "vantage/registry.h"

namespace vantage {
namespace {

class VuvMetricImpl final : public Metric {
 public:
  void Add(const ViewTrace& trace, const EvaluationContext&, VoxelMarks& marks,
           ScoreSums& sums) const override {
    double count = sums.sum;
    for (const TracedRay& ray : trace.rays) {
      for (std::uint32_t i = ray.begin; i < ray.end; ++i) {
        const TracedVoxel& voxel = trace.voxels[i];
        if (voxel.voxel_class != VoxelClass::kUnknown) continue;
        if (marks.Mark(voxel.index)) count += 1;
        break;
      }
    }
    sums.sum = count;
  }
};

}  // namespace

MetricInfo VuvMetric() {
  return {"vuv",
          "visible unknown voxels: distinct unknown voxels first touched by a ray",
          {},
          [](const ParamValues&) { return std::make_unique<VuvMetricImpl>(); }};
}

}  // namespace vantage
