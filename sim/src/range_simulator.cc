#include "vantage/sim/range_simulator.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace vantage::sim {

struct RangeSimulator::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
};

RangeSimulator::RangeSimulator(const Mesh& mesh) : embree_(std::make_unique<Embree>()) {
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
