// Voxel amount trade-off (Vasquez-Gomez 2009): rewards a view whose rays meet a desired share of
// known surface (for registration) and of occlusion plane (for new information).
#include "vantage/registry.h"

namespace vantage {
namespace {

// The area factor: a cubic rising from 0 at x = 0 to its peak 1 at x = a, back to 0 at x = 1.
double AreaFactor(double x, double a) {
  if (x <= a) return -2 * x * x * x / (a * a * a) + 3 * x * x / (a * a);
  const double d = a - 1;
  return (-2 * x * x * x + 3 * (a + 1) * x * x - 6 * a * x + 3 * a - 1) / (d * d * d);
}

class VoxelAmountTradeoffImpl final : public Metric {
 public:
  VoxelAmountTradeoffImpl(double alpha_occupied, double alpha_unknown)
      : alpha_occupied_(alpha_occupied), alpha_unknown_(alpha_unknown) {}

  // Rays meeting occupied surface first in counts[0], the occlusion plane in counts[1].
  void Add(const ViewTrace& trace, const EvaluationContext& context, VoxelMarks&,
           ScoreSums& sums) const override {
    std::uint64_t occupied = sums.counts[0];
    std::uint64_t occplane = sums.counts[1];
    for (const TracedRay& ray : trace.rays) {
      for (std::uint32_t i = ray.begin; i < ray.end; ++i) {
        const TracedVoxel& voxel = trace.voxels[i];
        if (voxel.voxel_class == VoxelClass::kFree) continue;
        // The first voxel that is not free classes the ray.
        if (voxel.voxel_class == VoxelClass::kOccupied) {
          occupied += 1;
        } else if (context.grid.IsFrontierUnknown(voxel.index)) {
          occplane += 1;
        }
        break;
      }
    }
    sums.counts[0] = occupied;
    sums.counts[1] = occplane;
    sums.rays += trace.rays.size();
  }
  double Total(const ScoreSums& sums) const override {
    if (sums.rays == 0) return 0;
    const double rays = double(sums.rays);
    return AreaFactor(double(sums.counts[0]) / rays, alpha_occupied_) +
           AreaFactor(double(sums.counts[1]) / rays, alpha_unknown_);
  }

 private:
  double alpha_occupied_;
  double alpha_unknown_;
};

}  // namespace

MetricInfo VoxelAmountTradeoffMetric() {
  return {"voxel_amount_tradeoff",
          "Vasquez-Gomez 2009 area factor over the shares of rays meeting occupied and occplane "
          "voxels",
          {ParamSpec::Double("alpha_occupied", 0.2, 0.01, 0.99,
                             "desired share of rays that meet known occupied surface"),
           ParamSpec::Double("alpha_unknown", 0.8, 0.01, 0.99,
                             "desired share of rays that meet the occlusion plane")},
          [](const ParamValues& values) {
            return std::make_unique<VoxelAmountTradeoffImpl>(values.Double("alpha_occupied"),
                                                             values.Double("alpha_unknown"));
          }};
}

}  // namespace vantage
