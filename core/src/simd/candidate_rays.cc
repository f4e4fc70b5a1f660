#include "simd/candidate_rays.h"

#include <algorithm>
#include <cmath>

namespace vantage::internal {

void CandidateRays(const Sensor& sensor, const Pose& pose, const Box& bounds, RowBand band,
                   std::vector<std::uint32_t>* rays) {
  const int width = sensor.config().width, height = sensor.config().height;
  int u0 = 0, u1 = width - 1, v0 = 0, v1 = height - 1;
  const Pose to_sensor = pose.inverse();
  double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
  bool in_front = true;
  for (int corner = 0; corner < 8 && in_front; ++corner) {
    const Vec3 world((corner & 1) ? bounds.max.x() : bounds.min.x(),
                     (corner & 2) ? bounds.max.y() : bounds.min.y(),
                     (corner & 4) ? bounds.max.z() : bounds.min.z());
    const Vec3 p = to_sensor * world;
    if (!(p.z() > 1e-9)) {
      in_front = false;
      break;
    }
    // The pixel whose centre ray passes through the point (Sensor: x = (u + 0.5 - w/2) / f).
    const double u = sensor.focal_x() * p.x() / p.z() + 0.5 * width - 0.5;
    const double v = sensor.focal_y() * p.y() / p.z() + 0.5 * height - 0.5;
    u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u);
    v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
  }
  if (in_front) {
    u0 = int(std::max(0.0, std::floor(u_lo) - 1)),
    u1 = int(std::min(width - 1.0, std::ceil(u_hi) + 1));
    v0 = int(std::max(0.0, std::floor(v_lo) - 1)),
    v1 = int(std::min(height - 1.0, std::ceil(v_hi) + 1));
  }
  v0 = std::max(v0, band.first_row);
  v1 = std::min(v1, band.first_row + band.rows - 1);
  rays->clear();
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      rays->push_back(std::uint32_t((v - band.first_row) * width + u));
    }
  }
}

}  // namespace vantage::internal
