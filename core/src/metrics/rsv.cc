// Rear side voxel (Kriegel 2015): rays whose first occupied voxel comes right after an unknown one.
#include "vantage/registry.h"

namespace vantage {
namespace {

class RsvMetricImpl final : public Metric {
 public:
  void Add(const ViewTrace& trace, const EvaluationContext&, VoxelMarks&,
           ScoreSums& sums) const override {
    double count = sums.sum;
    for (const TracedRay& ray : trace.rays) {
      if (ray.hit_occupied && ray.end - ray.begin >= 2 &&
          trace.voxels[ray.end - 2].voxel_class == VoxelClass::kUnknown) {
        count += 1;
      }
    }
    sums.sum = count;
  }
};

}  // namespace

MetricInfo RsvMetric() {
  return {"rsv",
          "rear side voxel: rays whose first occupied voxel is preceded by an unknown one",
          {},
          [](const ParamValues&) { return std::make_unique<RsvMetricImpl>(); }};
}

}  // namespace vantage
