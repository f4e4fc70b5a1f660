// OctoMap's ray set-up (computeRayKeys: Amanatides-Woo in its float/double arithmetic), written
// once for every scalar walk. The AVX-512 walk's set-up (avx512_dda.h) is its eight-lane twin: the
// same IEEE operations in the same order. The core library is built with -ffp-contract=off so that
// this arithmetic rounds as OctoMap's does.
#pragma once

#include <octomap/octomap_types.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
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
  // The parameter of the next cell border: where the next step enters its voxel (and where the
  // current voxel is left).
  double NextBorder() const { return std::min(std::min(t_max[0], t_max[1]), t_max[2]); }
  // Past the segment's length, where computeRayKeys stops listing.
  bool PastLength() const { return NextBorder() > length; }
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

// The first of t, t + d, (t + d) + d, ... (each sum rounded, as the DDA adds) that is not below
// `tau`, and in `additions` how many sums it took. Within one binade [2^(e-1), 2^e) the terms are
// multiples of its ulp u, and every sum t + d rounds the same way (by d's part below u), so the
// increment is the same for all of them, unless that part is exactly u / 2 (a tie, rounded to
// even: it depends on t). So the terms of a binade are jumped over in one multiplication, exactly,
// and the few near its end are added one by one; ties are added one by one throughout.
inline double SumUpTo(double t, double d, double tau, std::int64_t* additions) {
  std::int64_t n = 0;
  while (t < tau) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(t);
    const int exponent = int((bits >> 52) & 0x7FF);  // t in [2^E, 2^(E+1)), E = exponent - 1023
    if (t < 8 * d || exponent <= 53) {               // a few sums to the next binade: one by one
      t += d;
      ++n;
      continue;
    }
    const double upper = std::bit_cast<double>(std::uint64_t(exponent + 1) << 52);  // 2^(E+1)
    const double ulp = std::bit_cast<double>(std::uint64_t(exponent - 52) << 52);   // 2^(E-52)
    // d / ulp < 2^50 (t >= 8 d), so q * ulp and d - q * ulp are exact.
    const double q = std::floor(d / ulp);
    const double below = d - q * ulp;
    const double increment = (t + d) - t;  // exact: both within a factor of two
    const double stop = std::min(upper, tau);
    if (below != 0.5 * ulp && increment > 0) {
      // Two sums short of the binade's end or tau, so that every jumped sum stays inside; exact,
      // as multiples of the ulp inside the binade.
      const double jumps = std::floor((stop - t) / increment) - 2;
      if (jumps > 0) {
        t += jumps * increment;
        n += std::int64_t(jumps);
      }
    }
    while (t < stop) {  // the rest of the binade (all of it for a tie), one by one
      t += d;
      ++n;
    }
  }
  *additions = n;
  return t;
}

// Puts the ray in the state computeRayKeys' loop is in once it has crossed every cell border whose
// parameter lies below `tau`, and none at or above: each axis's border parameters are a sequence
// of their own (t_max, then repeatedly + t_delta, in the loop's arithmetic), and the loop crosses
// borders in increasing order of parameter, so an axis has stepped exactly as many times as its
// own parameters lie below tau (SumUpTo). The caller makes sure the loop would not have ended
// before tau (its end key and its length lie beyond).
inline void AdvanceTo(double tau, DdaRay* ray) {
  for (int i = 0; i < 3; ++i) {
    if (ray->step[i] == 0) continue;  // t_max is the largest double: never crossed
    std::int64_t steps = 0;
    ray->t_max[i] = SumUpTo(ray->t_max[i], ray->t_delta[i], tau, &steps);
    ray->key[i] += ray->step[i] * int(steps);
  }
}

}  // namespace vantage::internal
