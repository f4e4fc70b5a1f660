#include "vantage/sim/coverage.h"

#include <algorithm>
#include <nanoflann.hpp>
#include <random>

namespace vantage::sim {
namespace {

struct PointCloud {
  const std::vector<Vec3>& points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t index, std::size_t axis) const { return points[index][axis]; }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox&) const {
    return false;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>,
                                                   PointCloud, 3, std::size_t>;

}  // namespace

std::vector<Vec3> SampleSurface(const Mesh& mesh, std::size_t count, std::uint64_t seed) {
  std::vector<double> cumulative_area;
  double total = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]].cast<double>();
    total += 0.5 * (mesh.vertices[t[1]].cast<double>() - a)
                       .cross(mesh.vertices[t[2]].cast<double>() - a)
                       .norm();
    cumulative_area.push_back(total);
  }
  std::vector<Vec3> samples;
  if (total <= 0) return samples;
  std::mt19937_64 engine(seed);
  const auto uniform = [&engine] { return double(engine() >> 11) * 0x1.0p-53; };
  samples.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double pick = uniform() * total;
    const std::size_t triangle = std::min<std::size_t>(
        std::size_t(std::upper_bound(cumulative_area.begin(), cumulative_area.end(), pick) -
                    cumulative_area.begin()),
        mesh.triangles.size() - 1);
    const Eigen::Vector3i& t = mesh.triangles[triangle];
    // Uniform on the triangle: fold the unit square onto it.
    double u = uniform(), v = uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const Vec3 a = mesh.vertices[t[0]].cast<double>();
    samples.push_back(a + u * (mesh.vertices[t[1]].cast<double>() - a) +
                      v * (mesh.vertices[t[2]].cast<double>() - a));
  }
  return samples;
}

std::vector<std::size_t> IndicesNear(const std::vector<Vec3>& samples,
                                     const std::vector<Vec3>& points, double tolerance) {
  std::vector<std::size_t> near;
  if (samples.empty() || points.empty()) return near;
  const PointCloud cloud{points};
  const KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  const double limit = tolerance * tolerance;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    std::size_t nearest = 0;
    double distance_squared = 0;
    tree.knnSearch(samples[i].data(), 1, &nearest, &distance_squared);
    if (distance_squared <= limit) near.push_back(i);
  }
  return near;
}

std::vector<Vec3> SamplesNear(const std::vector<Vec3>& samples, const std::vector<Vec3>& points,
                              double tolerance) {
  std::vector<Vec3> near;
  for (const std::size_t i : IndicesNear(samples, points, tolerance)) near.push_back(samples[i]);
  return near;
}

double Coverage(const std::vector<Vec3>& samples, const std::vector<Vec3>& reconstructed,
                double tolerance) {
  if (samples.empty()) return 0.0;
  return double(SamplesNear(samples, reconstructed, tolerance).size()) / double(samples.size());
}

}  // namespace vantage::sim
