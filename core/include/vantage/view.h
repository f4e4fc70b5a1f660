// A view of the paper, V = (v, x, H(x)): the sensor pose (v and H(x), the same transform) and
// the robot state that produces it.
#pragma once

#include <cstdint>

#include "vantage/geometry.h"
#include "vantage/robot.h"

namespace vantage {

struct View {
  Pose sensor_pose = Pose::Identity();
  RobotState state;
};

// Distinct voxels a view sees, by class.
struct ViewStats {
  std::uint64_t occupied = 0;
  std::uint64_t free = 0;
  std::uint64_t unknown = 0;
  std::uint64_t rays_hit_occupied = 0;
  std::uint64_t rays = 0;
  std::uint64_t voxel_visits = 0;  // voxels traversed, counted per ray
};

}  // namespace vantage
