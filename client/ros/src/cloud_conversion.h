// A PointCloud2's bytes into a scan request, without ROS: the layout checked, finite points as
// hits, the NaN pixels of an organized cloud of the sensor's size as its rays without a return.
// And the voxel centres of a GetVoxels batch back into numbers. This header is C++17 (the ROS
// node includes it); its implementation uses the core's sensor and the wire library's floats.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/v1/planner.pb.h"

namespace vantage::ros_bridge {

// sensor_msgs/PointField's datatype for float32.
constexpr std::uint8_t kCloudFloat32 = 7;

struct CloudField {
  std::string name;
  std::uint8_t datatype = 0;
  std::uint32_t offset = 0;
};

// What a sensor_msgs/PointCloud2 says of its points; `data` is borrowed.
struct CloudBytes {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t point_step = 0;
  std::uint32_t row_step = 0;
  bool is_bigendian = false;
  std::vector<CloudField> fields;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

// Where x, y and z are in each point of a cloud, once its layout is checked: FLOAT32 fields
// inside the point, rows of row_step bytes, data that holds them all, little-endian.
struct CloudLayout {
  std::uint32_t x = 0, y = 0, z = 0;
};

// Empty when the cloud can be read (and *layout says where), else why not.
std::string CheckCloud(const CloudBytes& cloud, CloudLayout* layout);

// Finite points into request->points; a NaN point of an organized cloud of the sensor's size
// is its pixel's ray (vantage::Sensor's, row by row) into request->miss_directions, which clears
// free space out to the max depth; other NaN points are counted in *ignored.
void ConvertCloud(const CloudBytes& cloud, const CloudLayout& layout,
                  const v1::SensorConfig& sensor, v1::IntegrateScanRequest* request,
                  std::uint64_t* ignored);

struct Point3 {
  double x = 0, y = 0, z = 0;
};

// Packed float32 x, y, z (a VoxelBatch's centres) as points; empty bytes are no points. A length
// that is not a multiple of 12 leaves *error set and returns no points.
std::vector<Point3> PointsFromBytes(const std::string& bytes, std::string* error);

}  // namespace vantage::ros_bridge
