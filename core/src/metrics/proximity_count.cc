// Proximity count (Delmerico 2018): unknown voxels near known surface, weighted by visibility and
// by how close they are: P_vis(x) * max(0, d_max - d_occ(x)).
#include <dynamicEDT3D/dynamicEDT3D.h>

#include <cmath>

#include "vantage/registry.h"

namespace vantage {
namespace {

class ProximityCountImpl final : public Metric {
 public:
  explicit ProximityCountImpl(double max_distance) : max_distance_(max_distance) {}

  // The closeness per cell (a double), and the distance transform's cell (24 bytes) and map (a
  // bool) while it runs.
  std::uint64_t WorkspaceBytes(const WorkspaceGrid& grid) const override {
    return std::uint64_t(grid.size()) * (sizeof(double) + 24 + 1);
  }

  // d_occ for every grid cell at once, by a distance transform of the snapshot's occupied cells.
  Status Prepare(const EvaluationContext& context, const StopCheck& stop) override {
    const WorkspaceGrid& grid = context.grid;
    const double resolution = grid.model().resolution();
    const int max_cells = int(std::ceil(max_distance_ / resolution)) + 1;
    const int nx = grid.dim(0), ny = grid.dim(1), nz = grid.dim(2);
    // DynamicEDT3D takes ownership of the map and frees it with delete[].
    bool*** occupied = new bool**[nx];
    for (int x = 0; x < nx; ++x) {
      occupied[x] = new bool*[ny];
      for (int y = 0; y < ny; ++y) {
        occupied[x][y] = new bool[nz];
        for (int z = 0; z < nz; ++z) {
          const auto index =
              static_cast<std::uint32_t>(x + y * grid.Stride(1) + z * grid.Stride(2));
          occupied[x][y][z] = grid.Class(index) == VoxelClass::kOccupied;
        }
      }
    }
    DynamicEDT3D transform(max_cells * max_cells);
    transform.initializeMap(nx, ny, nz, occupied);
    VANTAGE_RETURN_IF_ERROR(PollStop(stop));
    transform.update(/*updateRealDist=*/true);
    // max(0, d_max - d_occ) per cell, so that Score has no branch on it.
    proximity_.assign(grid.size(), 0.0);
    for (int z = 0; z < nz; ++z) {
      for (int y = 0; y < ny; ++y) {
        for (int x = 0; x < nx; ++x) {
          const auto index =
              static_cast<std::uint32_t>(x + y * grid.Stride(1) + z * grid.Stride(2));
          const float distance = float(transform.getDistance(x, y, z) * resolution);
          proximity_[index] = std::max(0.0, max_distance_ - double(distance));
        }
      }
    }
    return Status::Ok();
  }

  void Add(const ViewTrace& trace, const EvaluationContext& context, VoxelMarks&,
           ScoreSums& sums) const override {
    // Without a branch on the class.
    AddVisibilityWeighted(trace, context.grid, sums, [&](const TracedVoxel& voxel) {
      return proximity_[voxel.index] * (voxel.voxel_class == VoxelClass::kUnknown ? 1.0 : 0.0);
    });
  }

 private:
  double max_distance_;
  std::vector<double> proximity_;
};

}  // namespace

MetricInfo ProximityCountMetric() {
  return {"proximity_count",
          "Delmerico 2018: visibility-weighted closeness of unknown voxels to occupied ones",
          {ParamSpec::Double("max_distance", 0.05, 0.001, 1.0,
                             "d_max (m): unknown voxels farther from occupied ones count 0")},
          [](const ParamValues& values) {
            return std::make_unique<ProximityCountImpl>(values.Double("max_distance"));
          }};
}

}  // namespace vantage
