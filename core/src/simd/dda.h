// OctoMap's ray set-up (computeRayKeys: Amanatides-Woo in its float/double arithmetic), written
// once for every scalar walk. The AVX-512 walk's set-up (avx512_dda.h) is its eight-lane twin: the
// same IEEE operations in the same order. The core library is built with -ffp-contract=off so that
// this arithmetic rounds as OctoMap's does.
#pragma once

#include <octomap/octomap_types.h>

#include <cmath>
#include <limits>

namespace vantage::internal {

constexpr int kTreeMaxVal = 32768;  // OctoMap's tree_max_val for 16 levels

// OctoMap's coordToKey for one coordinate (the float widened to double, as OcTreeBaseImpl does).
inline int CoordToKey(double resolution_factor, float coordinate) {
  return int(std::floor(resolution_factor * double(coordinate))) + kTreeMaxVal;
}

// OctoMap's keyToCoord.
inline double KeyToCoord(double resolution, int key) {
  return (double(key - kTreeMaxVal) + 0.5) * resolution;
}

// One ray's traversal state as computeRayKeys holds it after listing its first key.
struct DdaRay {
  int key[3];  // the current key: the ray's first
  int end[3];  // the key of the ray's end point, which computeRayKeys does not list
  int step[3];
  double t_max[3];
  double t_delta[3];
  double length;

  // computeRayKeys' step: along the axis of the smallest t_max, ties going to the later axis.
  void Step() {
    if (t_max[0] < t_max[1]) {
      if (t_max[0] < t_max[2]) {
        key[0] += step[0];
        t_max[0] += t_delta[0];
      } else {
        key[2] += step[2];
        t_max[2] += t_delta[2];
      }
    } else if (t_max[1] < t_max[2]) {
      key[1] += step[1];
      t_max[1] += t_delta[1];
    } else {
      key[2] += step[2];
      t_max[2] += t_delta[2];
    }
  }
  bool AtEnd() const { return key[0] == end[0] && key[1] == end[1] && key[2] == end[2]; }
  // Past the segment's length, where computeRayKeys stops listing.
  bool PastLength() const { return std::min(std::min(t_max[0], t_max[1]), t_max[2]) > length; }
};

// computeRayKeys' set-up from `from` to `to`, operation for operation. ray->key and ray->end are
// always set; false when both lie in one voxel (computeRayKeys then lists nothing), otherwise the
// first key listed is ray->key.
inline bool StartDda(const octomap::point3d& from, const octomap::point3d& to, double resolution,
                     double resolution_factor, DdaRay* ray) {
  for (int i = 0; i < 3; ++i) {
    ray->key[i] = CoordToKey(resolution_factor, from(i));
    ray->end[i] = CoordToKey(resolution_factor, to(i));
  }
  if (ray->AtEnd()) return false;
  octomap::point3d direction = to - from;
  const float length = float(direction.norm());
  direction /= length;
  for (int i = 0; i < 3; ++i) {
    ray->step[i] = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
    if (ray->step[i] != 0) {
      double border = KeyToCoord(resolution, ray->key[i]);
      border += float(ray->step[i] * resolution * 0.5);
      ray->t_max[i] = (border - from(i)) / direction(i);
      ray->t_delta[i] = resolution / std::fabs(direction(i));
    } else {
      ray->t_max[i] = std::numeric_limits<double>::max();
      ray->t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  ray->length = length;
  return true;
}

}  // namespace vantage::internal
