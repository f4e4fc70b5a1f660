// Geometric types shared by core: points, poses and axis-aligned boxes.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "vantage/status.h"

namespace vantage {

using Vec3 = Eigen::Vector3d;
// A rigid transform; a sensor pose is the sensor-to-world transform.
using Pose = Eigen::Isometry3d;

struct Box {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();

  Vec3 Center() const { return 0.5 * (min + max); }
  Vec3 Size() const { return max - min; }
  bool Contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  // Clips the ray origin + t * direction to the box; false when it misses. t_min/t_max in/out.
  bool ClipRay(const Vec3& origin, const Vec3& direction, double* t_min, double* t_max) const;
  // Whether the segment from `from` to `to` meets the box: ClipRay(from, to - from) on [0, 1],
  // without its branches, for loops over many rays. An axis the segment does not move along
  // bounds nothing where `from` lies in the box's slab and rules the segment out elsewhere. The
  // same answer as ClipRay wherever 1 / (to - from) is finite on the axes it moves along (any
  // segment between points of float coordinates); a move below 1e-308, from a face, may differ.
  bool MeetsSegment(const Vec3& from, const Vec3& to) const {
    constexpr double kInfinity = std::numeric_limits<double>::infinity();
    double lo = 0, hi = 1;
    bool outside = false;
    for (int axis = 0; axis < 3; ++axis) {
      const double d = to[axis] - from[axis];
      const double inverse = 1.0 / d;  // infinite where d is 0, and then not used
      const double t0 = (min[axis] - from[axis]) * inverse;
      const double t1 = (max[axis] - from[axis]) * inverse;
      const bool moves = d != 0.0;
      lo = std::max(lo, moves ? std::min(t0, t1) : -kInfinity);
      hi = std::min(hi, moves ? std::max(t0, t1) : kInfinity);
      // As ints: a branch-free or, which clang's -Wbitwise-instead-of-logical asks to see spelled.
      outside |= (!moves) & (int(from[axis] < min[axis]) | int(from[axis] > max[axis]));
    }
    return (!outside) & (lo <= hi);
  }
};

// OK when every coordinate is finite and min <= max on each axis; the message names `field`.
Status ValidateBox(const Box& box, const std::string& field);
// OK when every component is finite.
Status ValidateFinite(const Vec3& v, const std::string& field);
// invalid_argument naming `field` unless `pose` is finite and rigid (a rotation, no reflection).
Status ValidateRigidPose(const Pose& pose, const std::string& field);

Pose MakePose(const Vec3& position, const Eigen::Quaterniond& orientation);

// A camera pose at `eye` whose optical axis (z) points at `target`, with image-up (-y) as close
// to world +z as possible (world +y when looking straight up or down). eye != target.
Pose LookAt(const Vec3& eye, const Vec3& target);

// `count` unit directions spread evenly (a Fibonacci lattice) over the cap of the unit sphere
// whose z is at least `min_z` (-1: the whole sphere), from the top down.
std::vector<Vec3> FibonacciDirections(std::int64_t count, double min_z = -1.0);

}  // namespace vantage
