#include "vantage/sensor.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vantage {
namespace {

Status OutOfRange(const std::string& field, double value, const std::string& allowed) {
  std::ostringstream message;
  message << field << " must be " << allowed << ", got " << value;
  return Status::InvalidArgument(message.str());
}

}  // namespace

Status ValidateSensorConfig(const SensorConfig& config) {
  if (config.width < 1 || config.width > 4096) {
    return OutOfRange("sensor.width", config.width, "in [1, 4096]");
  }
  if (config.height < 1 || config.height > 4096) {
    return OutOfRange("sensor.height", config.height, "in [1, 4096]");
  }
  if (!(config.horizontal_fov_deg > 0 && config.horizontal_fov_deg < 179)) {
    return OutOfRange("sensor.horizontal_fov_deg", config.horizontal_fov_deg, "in (0, 179)");
  }
  if (!(config.vertical_fov_deg > 0 && config.vertical_fov_deg < 179)) {
    return OutOfRange("sensor.vertical_fov_deg", config.vertical_fov_deg, "in (0, 179)");
  }
  if (!(config.min_depth >= 0 && std::isfinite(config.min_depth))) {
    return OutOfRange("sensor.min_depth", config.min_depth, ">= 0 and finite");
  }
  if (!(config.max_depth > config.min_depth && std::isfinite(config.max_depth))) {
    return OutOfRange("sensor.max_depth", config.max_depth, "> sensor.min_depth and finite");
  }
  return Status::Ok();
}

Sensor::Sensor(const SensorConfig& config) : config_(config) {
  const Status valid = ValidateSensorConfig(config);
  if (!valid.ok()) throw std::invalid_argument(valid.message());
  const double deg = M_PI / 180.0;
  focal_x_ = 0.5 * config.width / std::tan(0.5 * config.horizontal_fov_deg * deg);
  focal_y_ = 0.5 * config.height / std::tan(0.5 * config.vertical_fov_deg * deg);
  rays_.reserve(std::size_t(config.width) * config.height);
  // Each ray passes through its pixel's centre on the image plane at z = 1.
  for (int v = 0; v < config.height; ++v) {
    for (int u = 0; u < config.width; ++u) {
      const double x = (u + 0.5 - 0.5 * config.width) / focal_x_;
      const double y = (v + 0.5 - 0.5 * config.height) / focal_y_;
      rays_.push_back(Vec3(x, y, 1.0).normalized());
    }
  }
}

}  // namespace vantage
