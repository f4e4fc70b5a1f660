#include "miss_cover.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "buffer_pool.h"
#include "simd/dda.h"

namespace vantage::internal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

double Dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Whether the half-line from `origin` along `direction` (with its `inverse`) meets the box
// [lo, hi] at parameters in (0, t_limit]: open (strictly inside on every axis) or closed.
template <bool kOpen>
bool Meets(const double origin[3], const double direction[3], const double inverse[3],
           const double lo[3], const double hi[3], double t_limit) {
  double t_in = 0, t_out = t_limit;
  for (int axis = 0; axis < 3; ++axis) {
    if (direction[axis] == 0.0) {
      const bool outside = kOpen ? (origin[axis] <= lo[axis] || origin[axis] >= hi[axis])
                                 : (origin[axis] < lo[axis] || origin[axis] > hi[axis]);
      if (outside) return false;
      continue;
    }
    double t0 = (lo[axis] - origin[axis]) * inverse[axis];
    double t1 = (hi[axis] - origin[axis]) * inverse[axis];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
  }
  return kOpen ? t_in < t_out : t_in <= t_out;
}

// A key's voxel's low face on an axis, as the DDA's borders lie (up to its rounding).
double LowFace(int key, double resolution) { return double(key - kTreeMaxVal) * resolution; }

}  // namespace

struct MissCover::Scratch {
  std::vector<float> coordinates;     // each end's (p, q)
  std::vector<std::uint32_t> bucket;  // each end's bucket, or kNoBucket outside the grid
  std::vector<std::uint32_t> index, bucket_start, next;
  std::vector<float> sorted_coordinates;
};

namespace {

constexpr std::uint32_t kNoBucket = std::numeric_limits<std::uint32_t>::max();

BufferPool<MissCover::Scratch>& ScratchBuffers() {
  static BufferPool<MissCover::Scratch> pool(48u << 20, [](const MissCover::Scratch& scratch) {
    return VectorBytes(scratch.coordinates) + VectorBytes(scratch.bucket) +
           VectorBytes(scratch.index) + VectorBytes(scratch.bucket_start) +
           VectorBytes(scratch.next) + VectorBytes(scratch.sorted_coordinates);
  });
  return pool;
}

}  // namespace

MissCover::~MissCover() { ScratchBuffers().GiveBack(std::move(scratch_)); }

MissCover::MissCover(const octomap::point3d& origin, const std::vector<octomap::point3d>& ends,
                     double range, double resolution, const int lo[3], const int hi[3],
                     ThreadPool* pool)
    : pool_(pool), resolution_(resolution), origin_float_(origin), ends_(&ends) {
  double low[3], high[3], centre[3];
  bool outside = false;
  for (int axis = 0; axis < 3; ++axis) {
    lo_[axis] = lo[axis];
    hi_[axis] = hi[axis];
    origin_[axis] = double(origin(axis));
    low[axis] = LowFace(lo[axis], resolution);
    high[axis] = LowFace(hi[axis] + 1, resolution);
    centre[axis] = 0.5 * (low[axis] + high[axis]);
    outside = outside || origin_[axis] < low[axis] - 2 * resolution ||
              origin_[axis] > high[axis] + 2 * resolution;
  }
  if (!outside || !(range > 0)) return;
  // The frame: w towards the box's centre, u and v across it.
  double w[3] = {centre[0] - origin_[0], centre[1] - origin_[1], centre[2] - origin_[2]};
  const double w_norm = std::sqrt(Dot(w, w));
  for (double& c : w) c /= w_norm;
  const int least = std::abs(w[0]) <= std::abs(w[1]) && std::abs(w[0]) <= std::abs(w[2]) ? 0
                    : std::abs(w[1]) <= std::abs(w[2])                                   ? 1
                                                                                         : 2;
  double e[3] = {0, 0, 0};
  e[least] = 1;
  double u[3] = {w[1] * e[2] - w[2] * e[1], w[2] * e[0] - w[0] * e[2], w[0] * e[1] - w[1] * e[0]};
  const double u_norm = std::sqrt(Dot(u, u));
  for (double& c : u) c /= u_norm;
  const double v[3] = {w[1] * u[2] - w[2] * u[1], w[2] * u[0] - w[0] * u[2],
                       w[0] * u[1] - w[1] * u[0]};
  for (int axis = 0; axis < 3; ++axis) {
    axis_u_[axis] = u[axis], axis_v_[axis] = v[axis], axis_w_[axis] = w[axis];
  }
  // Every corner of the box grown by two voxels at least a voxel in front of the origin (so every
  // voxel's centre is three and a half), and every ray long enough to end two voxels past the
  // farthest; the outline of the box grown by a voxel, over which the buckets lie.
  double farthest = 0;
  double p_lo = kInfinity, p_hi = -kInfinity, q_lo = kInfinity, q_hi = -kInfinity;
  for (int corner = 0; corner < 8; ++corner) {
    double far_offset[3], offset[3];
    for (int axis = 0; axis < 3; ++axis) {
      const bool up = (corner >> axis) & 1;
      far_offset[axis] =
          (up ? high[axis] + 2 * resolution : low[axis] - 2 * resolution) - origin_[axis];
      offset[axis] = (up ? high[axis] + resolution : low[axis] - resolution) - origin_[axis];
    }
    if (Dot(far_offset, axis_w_) < resolution) return;
    farthest = std::max(farthest, std::sqrt(Dot(far_offset, far_offset)));
    const double depth = Dot(offset, axis_w_);
    const double p = Dot(offset, axis_u_) / depth, q = Dot(offset, axis_v_) / depth;
    p_lo = std::min(p_lo, p), p_hi = std::max(p_hi, p);
    q_lo = std::min(q_lo, q), q_hi = std::max(q_hi, q);
  }
  if (range * (1 - 1e-6) < farthest + 2 * resolution) return;
  // Each ray is checked against this as it is sorted (SortRays): a caller's directions are unit
  // vectors only within a tolerance, so a ray may end short of `range`.
  shortest_allowed_ = (farthest + 2 * resolution) * (1 + 1e-6);
  // The margin: far above the DDA's own rounding (its borders move by a few 1e-8 of a voxel from
  // the half voxel it rounds to float, and by about 1e-16 of the distance for each of its sums),
  // far below a voxel.
  const double steps = 3.0 * range / resolution + 16.0;
  margin_ = 1e-4 * resolution + 4e-16 * steps * range;
  if (margin_ > resolution / 16) return;
  sphere_ = 0.5 * std::sqrt(3.0) * (resolution + 4 * margin_) * (1 + 1e-9);
  // Buckets whose diagonal is about the quick look's reach at the box's centre (CoverVoxel).
  const double bucket = 0.35 * resolution / w_norm;
  p_min_ = p_lo, q_min_ = q_lo;
  buckets_p_ = int(std::clamp(std::ceil((p_hi - p_lo) / bucket), 1.0, 2048.0));
  buckets_q_ = int(std::clamp(std::ceil((q_hi - q_lo) / bucket), 1.0, 2048.0));
  const double bucket_p = (p_hi - p_lo) / buckets_p_ * (1 + 1e-12);
  const double bucket_q = (q_hi - q_lo) / buckets_q_ * (1 + 1e-12);
  if (!(bucket_p > 0 && bucket_q > 0)) return;
  per_bucket_p_ = 1.0 / bucket_p, per_bucket_q_ = 1.0 / bucket_q;
  applies_ = true;
}

std::uint32_t MissCover::BucketOf(const octomap::point3d& end, double offset[3], float* p,
                                  float* q) const {
  for (int axis = 0; axis < 3; ++axis) offset[axis] = double(end(axis)) - origin_[axis];
  const double depth = Dot(offset, axis_w_);
  if (!(depth > 0)) return kNoBucket;
  *p = float(Dot(offset, axis_u_) / depth), *q = float(Dot(offset, axis_v_) / depth);
  const int bp = BucketP(double(*p)), bq = BucketQ(double(*q));
  if (bp < 0 || bp >= buckets_p_ || bq < 0 || bq >= buckets_q_) return kNoBucket;
  return std::uint32_t(bq) * std::uint32_t(buckets_p_) + std::uint32_t(bp);
}

bool MissCover::Prepare(const SettledVoxels& settled, bool always) {
  if (!applies_) return false;
  if (!always && !Pays(settled)) return false;
  scratch_ = ScratchBuffers().Take();
  // A ray that ends before the box's far side is the walk's: then all are.
  applies_ = SortRays(*ends_);
  return applies_;
}

bool MissCover::SortRays(const std::vector<octomap::point3d>& ends) {
  Scratch& scratch = *scratch_;
  const std::size_t count = ends.size();
  scratch.coordinates.resize(2 * count);
  scratch.bucket.resize(count);
  // Each ray's coordinates and bucket, by the direction to its end (the float end less the float
  // origin, exact in double): within a few 1e-7 of computeRayKeys' own direction, which the
  // outlines allow for.
  constexpr std::size_t kChunk = 8192;
  const std::size_t chunks = (count + kChunk - 1) / kChunk;
  std::vector<std::uint64_t> near(chunks, 0), short_rays(chunks, 0);
  const double shortest_squared = shortest_allowed_ * shortest_allowed_;
  const auto run_chunk = [&](std::size_t chunk, std::size_t) {
    const std::size_t last = std::min(count, (chunk + 1) * kChunk);
    // Counted here and stored once: the chunks' counters share cache lines between the threads.
    std::uint64_t chunk_near = 0, chunk_short = 0;
    for (std::size_t i = chunk * kChunk; i < last; ++i) {
      double d[3];
      float p = 0, q = 0;
      const std::uint32_t bucket = BucketOf(ends[i], d, &p, &q);
      chunk_short += Dot(d, d) < shortest_squared ? 1 : 0;
      scratch.bucket[i] = bucket;
      if (bucket == kNoBucket) continue;
      scratch.coordinates[2 * i] = p, scratch.coordinates[2 * i + 1] = q;
      ++chunk_near;
    }
    near[chunk] = chunk_near, short_rays[chunk] = chunk_short;
  };
  ParallelForOn(pool_, chunks, run_chunk);
  for (const std::uint64_t n : short_rays) {
    if (n > 0) return false;
  }
  for (const std::uint64_t n : near) rays_near_ += n;
  CountingSort();
  return true;
}

void MissCover::CountingSort() {
  // A counting sort by bucket, stable, in parts of the rays on the pool's threads: each part
  // counts its own rays per bucket, and then writes them after the earlier parts' rays of the
  // same bucket, so the order is the one a single pass gives.
  Scratch& scratch = *scratch_;
  const std::size_t count = scratch.bucket.size();
  const std::size_t buckets = std::size_t(buckets_p_) * std::size_t(buckets_q_);
  constexpr std::size_t kMostBucketsInParts = 1u << 20;  // each part keeps a count per bucket
  const std::size_t parts =
      pool_ != nullptr && buckets <= kMostBucketsInParts && count >= 65536 ? pool_->slots() : 1;
  std::vector<std::uint32_t>& next = scratch.next;  // part p's counts at [p * buckets, ...)
  next.assign(parts * buckets, 0);
  const auto part_rays = [&](std::size_t part) {
    return std::make_pair(count * part / parts, count * (part + 1) / parts);
  };
  const auto count_part = [&](std::size_t part, std::size_t) {
    std::uint32_t* counts = next.data() + part * buckets;
    const auto [first, last] = part_rays(part);
    for (std::size_t i = first; i < last; ++i) {
      if (scratch.bucket[i] != kNoBucket) ++counts[scratch.bucket[i]];
    }
  };
  const auto fill_part = [&](std::size_t part, std::size_t) {
    std::uint32_t* at = next.data() + part * buckets;
    const auto [first, last] = part_rays(part);
    for (std::size_t i = first; i < last; ++i) {
      if (scratch.bucket[i] == kNoBucket) continue;
      const std::uint32_t to = at[scratch.bucket[i]]++;
      scratch.index[to] = std::uint32_t(i);
      scratch.sorted_coordinates[2 * to] = scratch.coordinates[2 * i];
      scratch.sorted_coordinates[2 * to + 1] = scratch.coordinates[2 * i + 1];
    }
  };
  ParallelForOn(pool_, parts, count_part);
  // Each bucket's start, and each part's first place in it.
  std::vector<std::uint32_t>& start = scratch.bucket_start;
  start.assign(buckets + 1, 0);
  std::uint32_t placed = 0;
  for (std::size_t b = 0; b < buckets; ++b) {
    start[b] = placed;
    for (std::size_t part = 0; part < parts; ++part) {
      const std::uint32_t in_part = next[part * buckets + b];
      next[part * buckets + b] = placed;
      placed += in_part;
    }
  }
  start[buckets] = placed;
  scratch.index.resize(rays_near_);
  scratch.sorted_coordinates.resize(2 * rays_near_);
  ParallelForOn(pool_, parts, fill_part);
}

bool MissCover::Pays(const SettledVoxels& settled) const {
  // Wall-clock nanoseconds on two threads, roughly, from vantage-bench's loops: a walk's step; a
  // ray's coordinates, and its sort once near; a voxel's look at the snapshot, and the cover of
  // one a mark would change.
  constexpr double kStep = 1.7, kRay = 3.0, kSort = 4.0, kLook = 1.5, kCover = 35.0;
  // Every 16th ray: the share that comes near the box.
  const std::vector<octomap::point3d>& ends = *ends_;
  std::uint64_t rays_sampled = 0, rays_near = 0;
  for (std::size_t i = 0; i < ends.size(); i += 16, ++rays_sampled) {
    double d[3];
    float p = 0, q = 0;
    rays_near += BucketOf(ends[i], d, &p, &q) != kNoBucket ? 1 : 0;
  }
  const double near =
      double(ends.size()) * double(rays_near) / double(std::max<std::uint64_t>(rays_sampled, 1));
  std::uint64_t cells = 1;
  for (int axis = 0; axis < 3; ++axis) cells *= std::uint64_t(hi_[axis] - lo_[axis] + 1);
  const double walk = near * std::cbrt(double(cells)) * 1.2 * kStep;
  const double fixed = double(ends.size()) * kRay + near * kSort + double(cells) * kLook;
  if (fixed >= walk) return false;  // whatever the snapshot holds
  // Every 8th voxel along x, in every other row of every other layer: the share a free mark would
  // still change.
  std::uint64_t sampled = 0, open = 0;
  int key[3];
  for (key[2] = lo_[2]; key[2] <= hi_[2]; key[2] += 2) {
    for (key[1] = lo_[1]; key[1] <= hi_[1]; key[1] += 2) {
      const int start = ((key[1] - lo_[1]) / 2 + 3 * ((key[2] - lo_[2]) / 2)) % 8;
      for (key[0] = lo_[0] + start; key[0] <= hi_[0]; key[0] += 8) {
        ++sampled;
        open += settled(key) ? 0 : 1;
      }
    }
  }
  const double open_cells = sampled > 0 ? double(cells) * double(open) / double(sampled) : 0.0;
  return fixed + open_cells * kCover < walk;
}

MissCover::Ray MissCover::SetUpRay(std::uint32_t r) const {
  // computeRayKeys' direction, in its float arithmetic (StartDda).
  octomap::point3d direction = (*ends_)[scratch_->index[r]] - origin_float_;
  direction /= float(direction.norm());
  Ray ray;
  for (int axis = 0; axis < 3; ++axis) {
    ray.direction[axis] = double(direction(axis));
    ray.inverse[axis] = 1.0 / ray.direction[axis];
  }
  return ray;
}

bool MissCover::CoverVoxel(const int key[3], std::vector<std::uint32_t>* candidates,
                           std::vector<std::uint32_t>* walk) const {
  const Scratch& scratch = *scratch_;
  double centre[3];
  for (int axis = 0; axis < 3; ++axis) {
    centre[axis] = LowFace(key[axis], resolution_) + 0.5 * resolution_ - origin_[axis];
  }
  // The grown voxel's outline in gnomonic coordinates lies within its bounding sphere's: for a
  // point c + d with |d| <= r, |p(c + d) - p(c)| <= r (c_w + |c_u|) / (c_w (c_w - r)).
  const double c_u = Dot(centre, axis_u_), c_v = Dot(centre, axis_v_), c_w = Dot(centre, axis_w_);
  const double inverse_w = 1.0 / c_w;
  const double p = c_u * inverse_w, q = c_v * inverse_w;
  const double reach = sphere_ * inverse_w / (c_w - sphere_);
  const double dp = reach * (c_w + std::abs(c_u)), dq = reach * (c_w + std::abs(c_v));
  // A ray's coordinates lie within `slack` of its own direction's (their rounding, and the few
  // 1e-7 by which the end's direction differs from computeRayKeys' normalised one), many times
  // over.
  const double spread = 1 + std::abs(p) + std::abs(q) + dp + dq;
  const double slack = 1e-5 * spread * spread;
  const double p_lo = p - dp - slack, p_hi = p + dp + slack;
  const double q_lo = q - dq - slack, q_hi = q + dq + slack;
  const int bp0 = std::max(0, BucketP(p_lo)), bp1 = std::min(buckets_p_ - 1, BucketP(p_hi));
  const int bq0 = std::max(0, BucketQ(q_lo)), bq1 = std::min(buckets_q_ - 1, BucketQ(q_hi));
  if (bp0 > bp1 || bq0 > bq1) return false;
  // One pass over the rays near: first the quick look, by coordinates alone. A ray whose
  // coordinates lie within `inner` of the centre's (the angle between two directions is at most
  // the distance of their points on the plane w = 1) passes within |c| (distance + slack) of the
  // centre, inside the sphere inscribed in the voxel shrunk by the margin: robustly through it.
  // The rows from the centre's outwards, where such a ray is likeliest.
  const double distance = std::sqrt(Dot(centre, centre));
  const double inner = (0.5 * resolution_ - margin_) / distance * (1 - 1e-9) - slack;
  const float inner_squared = inner > 0 ? float(inner * inner * (1 - 1e-6)) : -1.0f;
  const float fp = float(p), fq = float(q);
  const int centre_q = std::clamp(BucketQ(q), bq0, bq1);
  std::vector<std::uint32_t>& near = *candidates;
  near.clear();
  for (int step = 0; step <= 2 * (bq1 - bq0); ++step) {
    const int bq = step % 2 == 0 ? centre_q + step / 2 : centre_q - (step + 1) / 2;
    if (bq < bq0 || bq > bq1) continue;
    const std::size_t row = std::size_t(bq) * std::size_t(buckets_p_);
    for (std::uint32_t r = scratch.bucket_start[row + bp0]; r < scratch.bucket_start[row + bp1 + 1];
         ++r) {
      const float ray_p = scratch.sorted_coordinates[2 * r];
      const float ray_q = scratch.sorted_coordinates[2 * r + 1];
      const float du = ray_p - fp, dv = ray_q - fq;
      if (du * du + dv * dv < inner_squared) return true;
      if (ray_p >= p_lo && ray_p <= p_hi && ray_q >= q_lo && ray_q <= q_hi) near.push_back(r);
    }
  }
  if (near.empty()) return false;
  // Then each ray near it, by its own direction: through the voxel shrunk by the margin (marked),
  // or outside it grown by twice the margin (it passes none), or else to be walked.
  double shrunk_lo[3], shrunk_hi[3], grown_lo[3], grown_hi[3];
  for (int axis = 0; axis < 3; ++axis) {
    const double low = LowFace(key[axis], resolution_);
    const double high = LowFace(key[axis] + 1, resolution_);
    shrunk_lo[axis] = low + margin_, shrunk_hi[axis] = high - margin_;
    grown_lo[axis] = low - 2 * margin_, grown_hi[axis] = high + 2 * margin_;
  }
  const std::size_t walk_before = walk->size();
  for (const std::uint32_t r : near) {
    const Ray ray = SetUpRay(r);
    if (Meets<true>(origin_, ray.direction, ray.inverse, shrunk_lo, shrunk_hi, kInfinity)) {
      walk->resize(walk_before);  // marked: the rays near it need not be walked for it
      return true;
    }
    if (Meets<false>(origin_, ray.direction, ray.inverse, grown_lo, grown_hi, kInfinity)) {
      walk->push_back(scratch.index[r]);
    }
  }
  return false;
}

std::vector<std::uint32_t> MissCover::Mark(const KeyMap& map, const SettledVoxels& settled) const {
  const std::size_t slots = pool_ != nullptr ? pool_->slots() : 1;
  // A cache line for each slot's lists: each voxel's look writes its list's end.
  struct alignas(64) SlotLists {
    std::vector<std::uint32_t> walk, candidates;
  };
  std::vector<SlotLists> lists(slots);
  const int slices = hi_[2] - lo_[2] + 1;
  const auto run_slice = [&](std::size_t slice, std::size_t slot) {
    int key[3];
    key[2] = lo_[2] + int(slice);
    for (key[1] = lo_[1]; key[1] <= hi_[1]; ++key[1]) {
      for (key[0] = lo_[0]; key[0] <= hi_[0]; ++key[0]) {
        if (settled(key)) continue;
        if (CoverVoxel(key, &lists[slot].candidates, &lists[slot].walk)) {
          MarkCell(map, map.Cell(key), 1);
        }
      }
    }
  };
  if (rays_near_ > 0) ParallelForOn(pool_, std::size_t(slices), run_slice);
  std::vector<std::uint32_t> walk;
  for (const SlotLists& more : lists) walk.insert(walk.end(), more.walk.begin(), more.walk.end());
  std::sort(walk.begin(), walk.end());
  walk.erase(std::unique(walk.begin(), walk.end()), walk.end());
  return walk;
}

}  // namespace vantage::internal
