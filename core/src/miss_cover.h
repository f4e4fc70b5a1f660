// A clipped scan's rays without a return, marked voxel by voxel instead of ray by ray: each voxel
// of the update box asks which rays could pass it, instead of each ray walking every voxel it
// passes. A dense sensor sends many rays through each voxel, and a walk per ray pays for the same
// voxel as many times; the voxels are fewer, and those a free mark leaves as they are (clamped
// free) need no look at all.
//
// Exact, as the walk is: OctoMap's traversal (computeRayKeys) of a ray is the exact traversal of
// the ray it sets up (the float origin and the float-normalised direction) through a grid whose
// borders its arithmetic moves by far less than the margin (about a ten-thousandth of a voxel). So
// a ray that passes through a voxel shrunk by the margin on every face visits it, and one that
// passes outside the voxel grown by twice the margin does not. A voxel with a ray of the first kind
// is marked here; a voxel without, but with rays of neither kind, hands those rays to the walk,
// which marks exactly what they visit.
#pragma once

#include <octomap/octomap_types.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "cell_update.h"
#include "simd/ray_walker.h"
#include "vantage/thread_pool.h"

namespace vantage::internal {

class MissCover {
 public:
  // The rays from `origin` to each of `ends` (rays without a return, about `range` long) against
  // the key box [lo, hi] (inclusive) at `resolution`. `ends` must outlive the cover.
  MissCover(const octomap::point3d& origin, const std::vector<octomap::point3d>& ends, double range,
            double resolution, const int lo[3], const int hi[3], ThreadPool* pool);
  ~MissCover();
  MissCover(const MissCover&) = delete;
  MissCover& operator=(const MissCover&) = delete;

  // False when the geometry does not allow a cover: the origin within two voxels of the box, part
  // of the box not in front of it, or rays that end within two voxels of it. Walk every ray then.
  bool applies() const { return applies_; }
  // Whether covering is less work than walking (from a sample of the rays and of the voxels
  // `settled` leaves) or `always`, and if so the rays sorted into buckets by direction, for Mark;
  // false too when a ray ends short of the box's far side (its direction not quite a unit vector).
  bool Prepare(const SettledVoxels& settled, bool always);
  // Rays whose direction comes near the box (after Prepare): about what a walk would walk.
  std::uint64_t rays_near() const { return rays_near_; }

  // Marks (bit 1) in `map` each voxel of the box that some ray passes robustly, but for those
  // `settled` says a mark leaves as they are; returns the rays (indices into `ends`, ascending)
  // that pass near a voxel no ray passes robustly: the walk must still walk them. Cells are written
  // by one thread each; nothing else may write `map` meanwhile.
  // After Prepare.
  std::vector<std::uint32_t> Mark(const KeyMap& map, const SettledVoxels& settled) const;

  struct Ray {
    double direction[3], inverse[3];  // computeRayKeys' own direction (float, normalised in float)
  };
  struct Scratch;

 private:
  bool Pays(const SettledVoxels& settled) const;
  // The bucket of the ray to `end` (kNoBucket outside the grid or behind the origin), its offset
  // from the origin (the float end less the float origin, exact in double) and its coordinates.
  std::uint32_t BucketOf(const octomap::point3d& end, double offset[3], float* p, float* q) const;
  // False (and nothing sorted) when a ray ends within two voxels of the box's far side.
  bool SortRays(const std::vector<octomap::point3d>& ends);
  // SortRays' last step: the rays near, by bucket (bucket_start, index, sorted_coordinates).
  void CountingSort();
  // Sorted ray r as computeRayKeys sets it up.
  Ray SetUpRay(std::uint32_t r) const;
  // The bucket column of coordinate p and row of q: one function for the rays and the voxels, so
  // that a ray within a voxel's outline lies in one of its buckets. Below the grid's low edge,
  // negative.
  int BucketP(double p) const { return Floor((p - p_min_) * per_bucket_p_); }
  int BucketQ(double q) const { return Floor((q - q_min_) * per_bucket_q_); }
  // floor(x), clamped to [-1, 10^6] (and -1 for NaN): truncation, which rounds towards zero, of a
  // value made non-negative, where std::floor is a library call on the baseline x86-64.
  static int Floor(double x) { return !(x >= -1.0) ? -1 : x > 1e6 ? 1000000 : int(x + 1.0) - 1; }
  // The voxel at `key`: marked (true), or its rays near but not through it added to `walk`.
  // `candidates` is the caller's scratch.
  bool CoverVoxel(const int key[3], std::vector<std::uint32_t>* candidates,
                  std::vector<std::uint32_t>* walk) const;

  ThreadPool* pool_;
  double resolution_;
  int lo_[3], hi_[3];
  bool applies_ = false;
  std::uint64_t rays_near_ = 0;
  octomap::point3d origin_float_;
  const std::vector<octomap::point3d>* ends_ = nullptr;
  double origin_[3];
  double axis_u_[3], axis_v_[3], axis_w_[3];  // the frame of the gnomonic coordinates
  double margin_ = 0;
  double sphere_ = 0;            // the radius of a grown voxel's bounding sphere
  double shortest_allowed_ = 0;  // a ray's least length: past the box's farthest corner
  // The grid of buckets over the box's outline in gnomonic coordinates.
  int buckets_p_ = 0, buckets_q_ = 0;
  double p_min_ = 0, q_min_ = 0, per_bucket_p_ = 1, per_bucket_q_ = 1;
  // Kept from scan to scan (Scratch): the rays by bucket (their coordinates, their indices into
  // `ends`) and each bucket's first ray (bucket b: [start[b], start[b + 1])).
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace vantage::internal
