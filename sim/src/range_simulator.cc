#include "vantage/sim/range_simulator.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace vantage::sim {

struct RangeSimulator::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

namespace {

// The point of triangle abc nearest p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 ClosestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

struct PointQueryState {
  const std::vector<Vec3>* vertices;
  const std::vector<Eigen::Vector3i>* triangles;
  Vec3 point;
  double nearest;
};

bool NearestTriangle(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<PointQueryState*>(args->userPtr);
  const Eigen::Vector3i& t = (*state->triangles)[args->primID];
  const std::vector<Vec3>& v = *state->vertices;
  const double distance =
      (state->point - ClosestOnTriangle(state->point, v[t[0]], v[t[1]], v[t[2]])).norm();
  if (distance >= state->nearest) return false;
  state->nearest = distance;
  args->query->radius = float(distance);  // only nearer triangles are visited from here on
  return true;
}

}  // namespace

RangeSimulator::RangeSimulator(const Mesh& mesh) : embree_(std::make_unique<Embree>()) {
  for (const Eigen::Vector3f& vertex : mesh.vertices)
    embree_->vertices.push_back(vertex.cast<double>());
  embree_->triangles = mesh.triangles;
  embree_->device = rtcNewDevice(nullptr);
  if (embree_->device == nullptr) throw std::runtime_error("Embree: cannot create a device");
  embree_->scene = rtcNewScene(embree_->device);
  RTCGeometry geometry = rtcNewGeometry(embree_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               mesh.vertices.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int axis = 0; axis < 3; ++axis) vertices[3 * i + axis] = mesh.vertices[i][axis];
  }
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int corner = 0; corner < 3; ++corner) {
      indices[3 * i + corner] = unsigned(mesh.triangles[i][corner]);
    }
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(embree_->scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(embree_->scene);
}

RangeSimulator::~RangeSimulator() {
  if (embree_->scene) rtcReleaseScene(embree_->scene);
  if (embree_->device) rtcReleaseDevice(embree_->device);
}

double RangeSimulator::CastRay(const Vec3& origin, const Vec3& direction) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit hit{};
  hit.ray.org_x = float(origin.x());
  hit.ray.org_y = float(origin.y());
  hit.ray.org_z = float(origin.z());
  hit.ray.dir_x = float(direction.x());
  hit.ray.dir_y = float(direction.y());
  hit.ray.dir_z = float(direction.z());
  hit.ray.tnear = 0.0f;
  hit.ray.tfar = std::numeric_limits<float>::infinity();
  hit.ray.mask = 0xFFFFFFFFu;
  hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(embree_->scene, &context, &hit);
  return hit.hit.geomID == RTC_INVALID_GEOMETRY_ID ? -1.0 : double(hit.ray.tfar);
}

double RangeSimulator::DistanceToSurface(const Vec3& point, double max_distance) const {
  RTCPointQuery query;
  query.x = float(point.x());
  query.y = float(point.y());
  query.z = float(point.z());
  query.time = 0.0f;
  query.radius = float(max_distance);
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  PointQueryState state{&embree_->vertices, &embree_->triangles, point, max_distance};
  rtcPointQuery(embree_->scene, &query, &context, NearestTriangle, &state);
  return state.nearest;
}

double RangeSimulator::SegmentClearance(const Vec3& from, const Vec3& to, double step,
                                        double max_distance) const {
  const int steps = std::max(1, int(std::ceil((to - from).norm() / step)));
  double least = max_distance;
  for (int i = 0; i <= steps; ++i) {
    least = std::min(least, DistanceToSurface(from + (to - from) * (double(i) / steps), least));
  }
  return least;
}

SimulatedScan RangeSimulator::Scan(const Sensor& sensor, const Pose& sensor_pose,
                                   const NoiseConfig& noise, std::uint64_t scan_index) const {
  SimulatedScan scan;
  std::mt19937_64 engine(noise.seed * 0x9E3779B97F4A7C15ull + scan_index);
  const auto uniform = [&engine] { return (double(engine() >> 11) + 0.5) * 0x1.0p-53; };
  const auto gaussian = [&] {  // Box-Muller, so the noise is the same on any platform
    return std::sqrt(-2.0 * std::log(uniform())) * std::cos(2 * M_PI * uniform());
  };
  const Vec3 origin = sensor_pose.translation();
  for (const Vec3& ray : sensor.rays()) {
    const double range = CastRay(origin, sensor_pose.linear() * ray);
    if (range < sensor.config().min_depth || range > sensor.config().max_depth) {
      scan.no_returns.push_back(ray);
      continue;
    }
    const double measured =
        noise.range_stddev > 0 ? range + noise.range_stddev * gaussian() : range;
    scan.points.push_back(measured * ray);
  }
  return scan;
}

}  // namespace vantage::sim
