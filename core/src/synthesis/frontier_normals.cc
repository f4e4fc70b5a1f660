// Frontier normals: for frontier-unknown voxels (optionally clustered on a grid), a view at a
// distance along the voxel's normal, looking back at it.
#include <array>
#include <cmath>
#include <map>

#include "vantage/registry.h"

namespace vantage {
namespace {

class FrontierNormalsImpl final : public SynthesisMethod {
 public:
  FrontierNormalsImpl(double distance, double cluster_size, std::int64_t max_candidates)
      : distance_(distance), cluster_size_(cluster_size), max_candidates_(max_candidates) {}

  StatusOr<std::vector<Pose>> Generate(const SynthesisContext& context,
                                       const StopCheck& stop) const override {
    struct Target {
      Vec3 position = Vec3::Zero();
      Vec3 normal = Vec3::Zero();
      double weight = 0;
    };
    std::vector<Target> targets;
    std::map<std::array<std::int64_t, 3>, Target> clusters;  // ordered: deterministic output
    const WorkspaceGrid& grid = context.grid;
    grid.ForEachWorkspaceIndex([&](std::uint32_t index) {
      if (!grid.IsFrontierUnknown(index)) return;
      const std::optional<Vec3> normal = grid.Normal(index);
      if (!normal) return;
      const Vec3 centre = context.model.CenterOf(grid.KeyAt(index));
      if (cluster_size_ <= 0) {
        targets.push_back({centre, *normal, 1});
        return;
      }
      const std::array<std::int64_t, 3> cell = {
          std::int64_t(std::floor(centre.x() / cluster_size_)),
          std::int64_t(std::floor(centre.y() / cluster_size_)),
          std::int64_t(std::floor(centre.z() / cluster_size_))};
      Target& cluster = clusters[cell];
      cluster.position += centre;
      cluster.normal += *normal;
      cluster.weight += 1;
    });
    VANTAGE_RETURN_IF_ERROR(PollStop(stop));
    for (auto& [cell, cluster] : clusters) {
      if (cluster.normal.squaredNorm() < 1e-12) continue;  // opposing normals cancel
      targets.push_back({cluster.position / cluster.weight, cluster.normal.normalized(), 1});
    }
    // Keep at most max_candidates, evenly spread over the list.
    const std::size_t keep = std::min<std::size_t>(targets.size(), std::size_t(max_candidates_));
    std::vector<Pose> poses;
    poses.reserve(keep);
    for (std::size_t i = 0; i < keep; ++i) {
      const Target& target = targets[i * targets.size() / keep];
      poses.push_back(LookAt(target.position + distance_ * target.normal, target.position));
    }
    return poses;
  }

 private:
  double distance_;
  double cluster_size_;
  std::int64_t max_candidates_;
};

}  // namespace

SynthesisInfo FrontierNormalsSynthesis() {
  return {"frontier_normals",
          "views along the normals of frontier-unknown voxels, looking back at them",
          {ParamSpec::Double("distance", 0.6, 0.01, 100.0, "distance from the voxel (m)"),
           ParamSpec::Double("cluster_size", 0.05, 0.0, 10.0,
                             "edge of the clustering grid (m); 0 keeps every voxel"),
           ParamSpec::Int("max_candidates", 256, 1, 100000, "most views returned")},
          [](const ParamValues& values) {
            return std::make_unique<FrontierNormalsImpl>(values.Double("distance"),
                                                         values.Double("cluster_size"),
                                                         values.Int("max_candidates"));
          }};
}

}  // namespace vantage
