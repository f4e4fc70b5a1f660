// Rear side entropy (Delmerico 2018): on rays that end on an occupied voxel, the
// visibility-weighted entropy of the run of unknown voxels directly in front of it.
#include "vantage/registry.h"

namespace vantage {
namespace {

class RearSideEntropyImpl final : public Metric {
 public:
  void Add(const ViewTrace& trace, const EvaluationContext& context, VoxelMarks&,
           ScoreSums& sums) const override {
    const WorkspaceGrid& grid = context.grid;
    double sum = sums.sum;
    for (const TracedRay& ray : trace.rays) {
      if (!ray.hit_occupied) continue;
      double run = 0;  // restarts at every known voxel
      // The voxels before the hit, which is the ray's last voxel.
      ForEachWithVisibility(trace, grid, ray.begin, ray.end - 1,
                            [&](const TracedVoxel& voxel, double visibility) {
                              if (voxel.voxel_class == VoxelClass::kUnknown) {
                                run += visibility * grid.Entropy(voxel.index);
                              } else {
                                run = 0;
                              }
                            });
      sum += run;
    }
    sums.sum = sum;
  }
};

}  // namespace

MetricInfo RearSideEntropyMetric() {
  return {"rear_side_entropy",
          "Delmerico 2018: visibility-weighted entropy of the unknown run in front of a hit",
          {},
          [](const ParamValues&) { return std::make_unique<RearSideEntropyImpl>(); }};
}

}  // namespace vantage
