#include "cloud_conversion.h"

#include <cmath>
#include <cstring>
#include <optional>

#include "vantage/sensor.h"
#include "vantage/wire/conversions.h"

namespace vantage::ros_bridge {

std::string CheckCloud(const CloudBytes& cloud, CloudLayout* layout) {
  std::uint32_t* offsets[3] = {&layout->x, &layout->y, &layout->z};
  const char* names[3] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    bool found = false;
    for (const CloudField& field : cloud.fields) {
      if (field.name != names[axis]) continue;
      if (field.datatype != kCloudFloat32) {
        return std::string("field ") + names[axis] + " is not FLOAT32";
      }
      if (std::uint64_t(field.offset) + 4 > cloud.point_step) {
        return std::string("field ") + names[axis] + " lies beyond point_step";
      }
      *offsets[axis] = field.offset;
      found = true;
    }
    if (!found) return std::string("it has no field ") + names[axis];
  }
  if (cloud.is_bigendian) return "it is big-endian";
  if (std::uint64_t(cloud.row_step) < std::uint64_t(cloud.width) * cloud.point_step) {
    return "row_step is below width * point_step";
  }
  if (cloud.size < std::uint64_t(cloud.row_step) * cloud.height) {
    return "data is shorter than row_step * height";
  }
  return "";
}

namespace {

// The sensor whose rays an organized cloud of its size has, row by row; none for another size.
std::optional<Sensor> PixelSensor(const CloudBytes& cloud, const v1::SensorConfig& proto) {
  if (cloud.height <= 1 || int(cloud.width) != proto.width() ||
      int(cloud.height) != proto.height()) {
    return std::nullopt;
  }
  SensorConfig config;
  config.width = proto.width();
  config.height = proto.height();
  config.horizontal_fov_deg = proto.horizontal_fov_deg();
  config.vertical_fov_deg = proto.vertical_fov_deg();
  config.min_depth = proto.min_depth();
  config.max_depth = proto.max_depth();
  if (!ValidateSensorConfig(config).ok()) return std::nullopt;
  return Sensor(config);
}

float FloatAt(const std::uint8_t* point, std::uint32_t offset) {
  float value;
  std::memcpy(&value, point + offset, sizeof(value));  // little-endian host, as checked
  return value;
}

}  // namespace

void ConvertCloud(const CloudBytes& cloud, const CloudLayout& layout,
                  const v1::SensorConfig& sensor_config, v1::IntegrateScanRequest* request,
                  std::uint64_t* ignored) {
  const std::optional<Sensor> sensor = PixelSensor(cloud, sensor_config);
  std::vector<Vec3> points, misses;
  points.reserve(std::size_t(cloud.width) * cloud.height);
  // Row by row, as vantage::Sensor orders its rays: pixel (u, v) is ray v * width + u.
  for (std::uint32_t v = 0; v < cloud.height; ++v) {
    const std::uint8_t* row = cloud.data + std::size_t(v) * cloud.row_step;
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const std::uint8_t* point = row + std::size_t(u) * cloud.point_step;
      const float x = FloatAt(point, layout.x), y = FloatAt(point, layout.y),
                  z = FloatAt(point, layout.z);
      if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) {
        points.emplace_back(x, y, z);
      } else if (sensor) {
        misses.push_back(sensor->rays()[std::size_t(v) * cloud.width + u]);
      } else {
        ++*ignored;
      }
    }
  }
  *request->mutable_points() = wire::PointsToBytes(points);
  *request->mutable_miss_directions() = wire::PointsToBytes(misses);
}

std::vector<Point3> PointsFromBytes(const std::string& bytes, std::string* error) {
  if (bytes.empty()) return {};
  std::vector<Vec3> points;
  const Status read = wire::PointsFromBytes(bytes, "centers", bytes.size() / 12, &points);
  if (!read.ok()) {
    *error = read.message();
    return {};
  }
  std::vector<Point3> out;
  out.reserve(points.size());
  for (const Vec3& p : points) out.push_back({p.x(), p.y(), p.z()});
  return out;
}

}  // namespace vantage::ros_bridge
