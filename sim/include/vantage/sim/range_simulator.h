// Range sensing against a triangle mesh with Embree: each of the sensor's rays is cast from a
// pose; a hit within the depth range gives a point, a miss gives none.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "vantage/sensor.h"
#include "vantage/sim/mesh.h"

namespace vantage::sim {

struct SimulatedScan {
  std::vector<Vec3> points;      // hits, in the sensor frame
  std::vector<Vec3> no_returns;  // unit directions (sensor frame) of rays that hit nothing in range
};

struct NoiseConfig {
  double range_stddev = 0.0;  // Gaussian noise on the range along each ray (m)
  std::uint64_t seed = 1;
};

class RangeSimulator {
 public:
  explicit RangeSimulator(const Mesh& mesh);
  ~RangeSimulator();
  RangeSimulator(const RangeSimulator&) = delete;
  RangeSimulator& operator=(const RangeSimulator&) = delete;

  // Thread-safe. `scan_index` varies the noise from scan to scan, reproducibly.
  SimulatedScan Scan(const Sensor& sensor, const Pose& sensor_pose, const NoiseConfig& noise = {},
                     std::uint64_t scan_index = 0) const;
  // The range along one world-frame ray to the first hit, or a negative value for a miss.
  double CastRay(const Vec3& origin, const Vec3& direction) const;
  // The distance from `point` to the nearest point of the surface, or `max_distance` when none is
  // nearer (Embree's point query, exact per triangle).
  double DistanceToSurface(const Vec3& point, double max_distance) const;
  // The least distance from the segment's points, `step` apart at most, to the surface (capped).
  double SegmentClearance(const Vec3& from, const Vec3& to, double step, double max_distance) const;

 private:
  struct Embree;
  std::unique_ptr<Embree> embree_;
};

}  // namespace vantage::sim
