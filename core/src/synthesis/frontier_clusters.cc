// Frontier clusters: views aimed at what is missing. The frontier voxels (unknown, with a free and
// an occupied face-neighbour: the edge of the known surface, the mouth of a cavity) are grouped
// into connected clusters, split on a grid so no cluster spans much of the object; each cluster
// is looked at along its opening direction (the mean of its voxels' free-space normals) from
// several stand-off distances, a view sliding back toward its cluster when an occupied voxel
// blocks the line of sight. A lattice of views on a sphere about the object goes with them, for
// the sides no frontier points at yet (the first plans, an object seen from one side).
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>

#include "vantage/registry.h"

namespace vantage {
namespace {

struct Cluster {
  Vec3 position_sum = Vec3::Zero();
  Vec3 normal_sum = Vec3::Zero();
  std::int64_t voxels = 0;
  std::uint32_t first_index = 0;  // its first voxel in scan order: a deterministic tie-break
};

struct Settings {
  double min_distance, max_distance;
  std::int64_t distances;
  double cluster_size;
  std::int64_t min_cluster_voxels, max_clusters;
  std::int64_t sphere_count;
  double sphere_radius;
};

// The frontier voxels' clusters: 26-connected components, each split by the cells of a grid of
// `cluster_size`, largest first.
std::vector<Cluster> FrontierClusters(const WorkspaceGrid& grid, double cluster_size) {
  std::vector<std::uint8_t> frontier(grid.size(), 0);
  grid.ForEachWorkspaceIndex(
      [&](std::uint32_t index) { frontier[index] = grid.IsFrontierUnknown(index) ? 1 : 0; });
  std::vector<Cluster> clusters;
  std::vector<std::uint32_t> stack;
  grid.ForEachWorkspaceIndex([&](std::uint32_t seed) {
    if (frontier[seed] != 1) return;
    // One component, flood-filled; its voxels grouped by grid cell.
    std::map<std::array<std::int64_t, 3>, Cluster> cells;  // ordered: deterministic output
    frontier[seed] = 2;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const std::uint32_t index = stack.back();
      stack.pop_back();
      const Vec3 centre = grid.CenterAt(index);
      const std::array<std::int64_t, 3> cell = {
          std::int64_t(std::floor(centre.x() / cluster_size)),
          std::int64_t(std::floor(centre.y() / cluster_size)),
          std::int64_t(std::floor(centre.z() / cluster_size))};
      const auto [it, added] = cells.try_emplace(cell);
      Cluster& cluster = it->second;
      if (added) cluster.first_index = index;
      cluster.position_sum += centre;
      if (const std::optional<Vec3> normal = grid.Normal(index)) cluster.normal_sum += *normal;
      ++cluster.voxels;
      // The ring keeps every neighbour of a workspace voxel inside the grid; ring cells are never
      // frontier.
      for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const auto next = static_cast<std::uint32_t>(std::int64_t(index) + dx * grid.Stride(0) +
                                                         dy * grid.Stride(1) + dz * grid.Stride(2));
            if (frontier[next] == 1) {
              frontier[next] = 2;
              stack.push_back(next);
            }
          }
        }
      }
    }
    for (auto& [cell, cluster] : cells) clusters.push_back(cluster);
  });
  std::sort(clusters.begin(), clusters.end(), [](const Cluster& a, const Cluster& b) {
    if (a.voxels != b.voxels) return a.voxels > b.voxels;
    return a.first_index < b.first_index;
  });
  return clusters;
}

// How far from `target` along `direction` the line of sight stays clear of occupied voxels, up to
// `distance`: the distance itself when nothing blocks it, else a voxel short of the first
// occupied voxel met (beyond the target's own voxel and its neighbour).
double ClearDistance(const WorkspaceGrid& grid, const PartialModel& model, const Vec3& target,
                     const Vec3& direction, double distance) {
  const double resolution = model.resolution();
  const double step = 0.5 * resolution;
  for (double t = 1.5 * resolution; t <= distance; t += step) {
    const Vec3 point = target + t * direction;
    const std::optional<VoxelKey> key = model.KeyOf(point);
    if (!key || !model.InWorkspace(*key)) continue;  // nothing is known outside the workspace
    if (grid.Class(grid.Index(*key)) == VoxelClass::kOccupied) return t - 1.5 * resolution;
  }
  return distance;
}

class FrontierClustersImpl final : public SynthesisMethod {
 public:
  explicit FrontierClustersImpl(const Settings& settings) : settings_(settings) {}

  // The frontier marks, a byte a cell.
  std::uint64_t WorkspaceBytes(const WorkspaceGrid& grid) const override { return grid.size(); }

  StatusOr<std::vector<Pose>> Generate(const SynthesisContext& context,
                                       const StopCheck& stop) const override {
    if (settings_.min_distance > settings_.max_distance) {
      return Status::InvalidArgument(
          "synthesis 'frontier_clusters': min_distance (" + std::to_string(settings_.min_distance) +
          ") is beyond max_distance (" + std::to_string(settings_.max_distance) + ")");
    }
    const WorkspaceGrid& grid = context.grid;
    const PartialModel& model = context.model;
    const std::vector<Cluster> clusters = FrontierClusters(grid, settings_.cluster_size);
    VANTAGE_RETURN_IF_ERROR(PollStop(stop));
    // A view nearer its target than the sensor's least depth (and a voxel) would see nothing of it.
    const double nearest = context.sensor.config().min_depth + model.resolution();
    std::vector<Pose> poses;
    std::int64_t aimed = 0;
    for (const Cluster& cluster : clusters) {
      if (aimed == settings_.max_clusters) break;
      if (cluster.voxels < settings_.min_cluster_voxels) break;  // sorted: the rest are smaller
      if (cluster.normal_sum.squaredNorm() < 1e-12) continue;    // opposing normals cancel
      ++aimed;
      const Vec3 target = cluster.position_sum / double(cluster.voxels);
      const Vec3 direction = cluster.normal_sum.normalized();
      const double clear = ClearDistance(grid, model, target, direction, settings_.max_distance);
      double last = -1;
      for (std::int64_t i = 0; i < settings_.distances; ++i) {
        const double wanted =
            settings_.distances == 1
                ? settings_.max_distance
                : settings_.min_distance + (settings_.max_distance - settings_.min_distance) *
                                               double(i) / double(settings_.distances - 1);
        // Blocked: slid back toward the cluster, to just short of what blocks it.
        const double distance = std::min(wanted, clear);
        if (distance < nearest || distance <= last + model.resolution()) continue;
        last = distance;
        poses.push_back(LookAt(target + distance * direction, target));
      }
    }
    const double sphere_radius =
        settings_.sphere_radius > 0 ? settings_.sphere_radius : FittedViewSphereRadius(context);
    for (const Vec3& direction : FibonacciDirections(settings_.sphere_count)) {
      poses.push_back(
          LookAt(context.object_center + sphere_radius * direction, context.object_center));
    }
    return poses;
  }

 private:
  Settings settings_;
};

}  // namespace

SynthesisInfo FrontierClustersSynthesis() {
  return {
      "frontier_clusters",
      "views along the opening direction of frontier clusters (edges of the known surface, "
      "cavity mouths) at several stand-offs, sliding back when blocked, and a view sphere",
      {ParamSpec::Double("min_distance", 0.4, 0.01, 100.0, "nearest stand-off from a cluster (m)"),
       ParamSpec::Double("max_distance", 1.0, 0.01, 100.0, "farthest stand-off from a cluster (m)"),
       ParamSpec::Int("distances", 3, 1, 16,
                      "stand-offs per cluster, evenly from min_distance to max_distance"),
       ParamSpec::Double("cluster_size", 0.1, 0.001, 10.0,
                         "edge of the grid that splits connected frontier into clusters (m)"),
       ParamSpec::Int("min_cluster_voxels", 3, 1, 1000000,
                      "smaller clusters are not aimed at (stray voxels)"),
       ParamSpec::Int("max_clusters", 24, 0, 10000, "the largest clusters aimed at"),
       ParamSpec::Int("sphere_count", 32, 0, 100000,
                      "views on the sphere about the object centre besides (0: none)"),
       ParamSpec::Double("sphere_radius", 0.0, 0.0, 100.0,
                         "that sphere's radius (m); 0: fitted, as view_sphere's radius 0")},
      [](const ParamValues& values) {
        const Settings settings{values.Double("min_distance"),    values.Double("max_distance"),
                                values.Int("distances"),          values.Double("cluster_size"),
                                values.Int("min_cluster_voxels"), values.Int("max_clusters"),
                                values.Int("sphere_count"),       values.Double("sphere_radius")};
        return std::make_unique<FrontierClustersImpl>(settings);
      }};
}

}  // namespace vantage
