// Keys and points cross to and from OctoMap here and nowhere else: the conversions the partial
// model's files (partial_model.cc, scan_integration.cc) share.
#pragma once

#include <octomap/OcTreeKey.h>
#include <octomap/octomap_types.h>

#include "vantage/geometry.h"
#include "vantage/partial_model.h"

namespace vantage::internal {

inline octomap::OcTreeKey ToOctomap(const VoxelKey& key) { return {key[0], key[1], key[2]}; }
inline VoxelKey FromOctomap(const octomap::OcTreeKey& key) { return {key[0], key[1], key[2]}; }

// A point in OctoMap's float arithmetic: each coordinate rounded to float.
inline octomap::point3d ToOctomap(const Vec3& point) {
  return octomap::point3d(static_cast<float>(point.x()), static_cast<float>(point.y()),
                          static_cast<float>(point.z()));
}
inline Vec3 FromOctomap(const octomap::point3d& point) {
  return Vec3(point.x(), point.y(), point.z());
}

}  // namespace vantage::internal
