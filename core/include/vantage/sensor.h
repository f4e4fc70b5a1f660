// A perspective range sensor: w x h unit rays through a pinhole image plane, in the camera
// optical frame (z forward, x right, y down).
#pragma once

#include <vector>

#include "vantage/geometry.h"
#include "vantage/status.h"

namespace vantage {

struct SensorConfig {
  int width = 160;                 // rays per image row
  int height = 120;                // rays per image column
  double horizontal_fov_deg = 58;  // full angle
  double vertical_fov_deg = 45;    // full angle
  double min_depth = 0.1;          // metres along the ray
  double max_depth = 3.0;
};

// OK or invalid_argument naming the field ("sensor.width must be in [1, 4096], got 0").
Status ValidateSensorConfig(const SensorConfig& config);

class Sensor {
 public:
  // config must be valid (ValidateSensorConfig); throws std::invalid_argument otherwise.
  explicit Sensor(const SensorConfig& config);

  const SensorConfig& config() const { return config_; }
  // Unit rays in the sensor frame, row-major (v * width + u).
  const std::vector<Vec3>& rays() const { return rays_; }
  // The optical axis, +z of the sensor frame.
  static Vec3 DirectorRay() { return Vec3::UnitZ(); }
  double focal_x() const { return focal_x_; }
  double focal_y() const { return focal_y_; }

 private:
  SensorConfig config_;
  double focal_x_;
  double focal_y_;
  std::vector<Vec3> rays_;
};

}  // namespace vantage
