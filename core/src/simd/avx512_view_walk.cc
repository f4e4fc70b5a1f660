// The AVX-512 view walk: views traced eight rays at a time for the fast engine. Compiled only for
// x86-64 (see core/CMakeLists.txt); run only where the CPU has AVX-512 F, DQ and VL
// (RayWalkAvailable).
//
// GCC 12 flags the intrinsics' own _mm512_undefined_* operands as maybe-uninitialized wherever they
// are inlined; the operands are don't-cares by definition. (Clang has no -Wmaybe-uninitialized.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#pragma GCC diagnostic ignored "-Wuninitialized"

#include "simd/avx512_view_walk.h"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "simd/avx512_dda.h"
#include "simd/candidate_rays.h"

namespace vantage::internal {
namespace {

static_assert(sizeof(TracedVoxel) == 8 && offsetof(TracedVoxel, voxel_class) == 4,
              "the wide walker writes a TracedVoxel as one word: index, then the class byte");

// A tracer's buffers, reused from view to view: one record buffer per lane plus one for the rays
// that do not walk, each ray's buffer, and the walk's log of finished rays.
struct TraceScratch {
  static constexpr int kDirect =
      8;  // lane_records[8]: rays that miss the workspace or cover one voxel
  std::vector<TracedVoxel> lane_records[9];
  std::vector<std::uint8_t> ray_lane;
  std::vector<std::uint64_t> finished_rays;
  std::vector<std::uint32_t> candidate_rays;  // the rays that may meet the workspace
};

// The rays of a view that walk, set up a batch at a time (clipped to the workspace, then
// computeRayKeys' set-up), eight per step, and kept packed: the walker refills its lanes from the
// front. One array element per ray.
struct WalkingRays {
  static constexpr std::size_t kBatch = 256;                // rays set up at once: stays in L1/L2
  static constexpr std::size_t kCapacity = kBatch + 8 + 8;  // plus leftovers, plus full stores
  alignas(64) double direction[3][kBatch];
  alignas(64) std::int64_t ray[kCapacity];
  alignas(64) std::int64_t index[kCapacity];
  alignas(64) std::int64_t end_index[kCapacity];
  alignas(64) std::int64_t index_step[3][kCapacity];
  alignas(64) double t_max[3][kCapacity];
  alignas(64) double t_delta[3][kCapacity];
  alignas(64) double length[kCapacity];
  std::size_t count = 0;  // rays [cursor, count) wait for a lane
  std::size_t cursor = 0;
};

// What the view tracer reads: the set-up, the workspace classes with the ring marked, and a bound
// on one ray's records.
struct WideGrid {
  const ViewWalkSetUp& set_up;
  const std::uint8_t* classes;  // the grid's WalkClassData
  std::uint32_t max_ray_voxels;
};

// Traces one view eight rays at a time. Each lane takes the next ray as soon as its own ends; its
// records go to its buffer, and a log of finished rays says where each ray's are, so that Layout
// can put them in sensor order. The first key and the end voxel are walked in the lanes too (a
// fresh lane records its key without stepping; an ended lane records the end voxel), so no lane
// leaves the vector loop for a ray's bookkeeping.
class WideViewTracer {
 public:
  WideViewTracer(const WideGrid& grid, const Pose& sensor_pose, RowBand band, TraceScratch* scratch,
                 ViewTrace* trace, const StopCheck* stop)
      : stop_(stop),
        grid_(grid),
        rotation_(sensor_pose.linear()),
        origin_(sensor_pose.translation()),
        rays_(grid.set_up.sensor.rays().data() +
              std::size_t(band.first_row) * std::size_t(grid.set_up.sensor.config().width)),
        ray_count_(std::size_t(band.rows) * std::size_t(grid.set_up.sensor.config().width)),
        scratch_(scratch),
        trace_(trace) {
    trace->stopped = false;
    trace->over_allowance = false;
    candidates_ = &scratch->candidate_rays;
    // The rays that cannot meet the workspace trace nothing: laid out from the direct buffer,
    // empty. A large sensor's buffers take seconds to touch the first time: they grow in steps
    // between which the stop is polled.
    std::vector<TracedVoxel>& direct = scratch->lane_records[TraceScratch::kDirect];
    if (!GrowPolled(&trace->rays, ray_count_, TracedRay{}) ||
        !GrowPolled(&scratch->ray_lane, ray_count_, std::uint8_t(TraceScratch::kDirect)) ||
        !GrowPolled(&scratch->finished_rays, 2 * (ray_count_ + 8), std::uint64_t(0)) ||
        !GrowPolled(&direct, std::max(direct.size(), ray_count_), TracedVoxel{})) {
      trace->stopped = true;
      scratch->candidate_rays.clear();
      return;
    }
    // Every ray empty and direct until the walk says otherwise (TracedRay{} is all zero bytes).
    std::memset(static_cast<void*>(trace->rays.data()), 0, ray_count_ * sizeof(TracedRay));
    std::memset(scratch->ray_lane.data(), TraceScratch::kDirect, ray_count_);
    for (int lane = 0; lane < 8; ++lane) {
      std::vector<TracedVoxel>& records = scratch->lane_records[lane];
      if (records.size() < 4 * grid.max_ray_voxels) records.resize(4 * grid.max_ray_voxels);
    }
    CandidateRays(grid.set_up.sensor, sensor_pose, grid.set_up.bounds, band,
                  &scratch->candidate_rays);
  }

  // Walks the view's rays; then logged() rays are in finished_rays: their tags (the ray in the
  // low 32 bits, its lane above, bit 40 when it ended on an occupied voxel), then, rays.size() + 8
  // words on, their spans in the lane's buffer (begin in the high 32 bits, end in the low).
  __attribute__((target("avx512f,avx512dq,avx512vl"))) void Run();
  // Puts the logged rays' records into the trace in sensor order, the ring's records trimmed.
  __attribute__((target("avx512f,avx512dq,avx512vl"))) void Layout();

 private:
  // The directions of candidate rays [first, first + count), by the same Eigen expression as the
  // reference engine's (so compiled without AVX-512); the rest of the batch is zero.
  __attribute__((noinline)) void Directions(std::size_t first, std::size_t count) {
    for (std::size_t k = 0; k < WalkingRays::kBatch; ++k) {
      Vec3 direction = Vec3::Zero();
      if (k < count) direction = rotation_ * rays_[(*candidates_)[first + k]];
      for (int axis = 0; axis < 3; ++axis) walking_.direction[axis][k] = direction[axis];
    }
  }

  __attribute__((noinline, target("avx512f,avx512dq,avx512vl"))) void SetUpBatch();
  __attribute__((noinline)) void Grow(unsigned lanes, std::uint64_t* base, std::uint64_t* out,
                                      std::uint64_t* out_limit);
  // The voxels the eight lanes have recorded for this view, from their record pointers.
  static std::size_t RecordedVoxels(const std::uint64_t* base, const std::uint64_t* out) {
    std::size_t recorded = 0;
    for (int lane = 0; lane < 8; ++lane) recorded += (out[lane] - base[lane]) / sizeof(TracedVoxel);
    return recorded;
  }
  // The address past which a lane's buffer may not hold a whole ray.
  std::uint64_t OutLimit(int lane) const {
    const std::vector<TracedVoxel>& records = scratch_->lane_records[lane];
    return reinterpret_cast<std::uint64_t>(records.data() +
                                           (records.size() - grid_.max_ray_voxels));
  }

  // Resizes `v` to `n` (new elements `value`) in steps, polling the stop between them; false when
  // it said stop.
  template <typename T>
  bool GrowPolled(std::vector<T>* v, std::size_t n, const T& value) const {
    constexpr std::size_t kStep = std::size_t(1) << 20;
    if (v->capacity() < n) v->reserve(n);  // address space only: no page is touched
    while (v->size() < n) {
      if (stop_ != nullptr && !PollStop(*stop_).ok()) return false;
      v->resize(std::min(n, v->size() + kStep), value);
    }
    v->resize(n);
    return true;
  }

  const StopCheck* stop_;  // may be null
  std::size_t batches_ = 0;
  const WideGrid& grid_;
  const Eigen::Matrix3d rotation_;
  const Vec3 origin_;
  const Vec3* rays_;       // the band's first ray
  std::size_t ray_count_;  // the band's rays
  TraceScratch* scratch_;
  ViewTrace* trace_;
  const std::vector<std::uint32_t>* candidates_;  // the rays set up, in sensor order
  std::size_t set_up_ = 0;                        // candidate rays set up so far
  std::uint32_t direct_ = 0;                      // records in the direct buffer
  std::size_t logged_ = 0;                        // rays in the walk's log
  WalkingRays walking_;
};

// RaySegment, then StartDda and ToWideRay, for the next batch of rays: the same operations as the
// scalar functions in the same order. Rays that walk are packed behind those still waiting; the
// others are finished here.
void WideViewTracer::SetUpBatch() {
  const ViewWalkSetUp& s = grid_.set_up;
  WalkingRays& w = walking_;
  // The rays still waiting move to the front.
  const std::size_t waiting = w.count - w.cursor;
  for (std::size_t i = 0; i < waiting; ++i) {
    const std::size_t from = w.cursor + i;
    w.ray[i] = w.ray[from];
    w.index[i] = w.index[from];
    w.end_index[i] = w.end_index[from];
    for (int axis = 0; axis < 3; ++axis) {
      w.index_step[axis][i] = w.index_step[axis][from];
      w.t_max[axis][i] = w.t_max[axis][from];
      w.t_delta[axis][i] = w.t_delta[axis][from];
    }
    w.length[i] = w.length[from];
  }
  w.cursor = 0;
  w.count = waiting;

  const std::size_t first = set_up_;
  const std::size_t count = std::min(WalkingRays::kBatch, candidates_->size() - first);
  set_up_ += count;
  Directions(first, count);
  const Box& bounds = s.bounds;
  const double inset = 1e-6 * s.resolution;
  const __m512d inset_v = _mm512_set1_pd(inset);
  std::vector<TracedVoxel>& direct = scratch_->lane_records[TraceScratch::kDirect];
  for (std::size_t k = 0; k < count; k += 8) {
    __m512d direction[3];
    for (int axis = 0; axis < 3; ++axis) direction[axis] = _mm512_load_pd(&w.direction[axis][k]);
    // Box::ClipRay; a lane's bit leaves `inside` where the scalar code returns false.
    const __mmask8 valid = count - k >= 8 ? 0xFF : __mmask8((1u << (count - k)) - 1);
    __mmask8 inside = valid;
    __m512d lo = _mm512_set1_pd(s.sensor.config().min_depth);
    __m512d hi = _mm512_set1_pd(s.sensor.config().max_depth);
    for (int axis = 0; axis < 3; ++axis) {
      const __mmask8 parallel =
          _mm512_cmp_pd_mask(direction[axis], _mm512_setzero_pd(), _CMP_EQ_OQ);
      if (origin_[axis] < bounds.min[axis] || origin_[axis] > bounds.max[axis]) {
        inside = __mmask8(inside & ~parallel);
      }
      const __mmask8 crossing = __mmask8(inside & ~parallel);
      const __m512d inv = _mm512_div_pd(_mm512_set1_pd(1.0), direction[axis]);
      const __m512d t0 = _mm512_mul_pd(_mm512_set1_pd(bounds.min[axis] - origin_[axis]), inv);
      const __m512d t1 = _mm512_mul_pd(_mm512_set1_pd(bounds.max[axis] - origin_[axis]), inv);
      const __mmask8 swap = _mm512_cmp_pd_mask(t0, t1, _CMP_GT_OQ);
      const __m512d near = _mm512_mask_mov_pd(t0, swap, t1);
      const __m512d far = _mm512_mask_mov_pd(t1, swap, t0);
      lo = _mm512_mask_mov_pd(lo, _mm512_mask_cmp_pd_mask(crossing, lo, near, _CMP_LT_OQ), near);
      hi = _mm512_mask_mov_pd(hi, _mm512_mask_cmp_pd_mask(crossing, far, hi, _CMP_LT_OQ), far);
      inside = __mmask8(inside & ~_mm512_mask_cmp_pd_mask(crossing, lo, hi, _CMP_GT_OQ));
    }
    // RaySegment: too short a segment is none; its ends, inset, as floats.
    inside = __mmask8(
        inside & ~_mm512_cmp_pd_mask(_mm512_sub_pd(hi, lo), _mm512_set1_pd(2 * inset), _CMP_LE_OQ));
    const __m512d t_from = _mm512_add_pd(lo, inset_v);
    const __m512d t_to = _mm512_sub_pd(hi, inset_v);
    __m256 from[3], to[3];
    for (int axis = 0; axis < 3; ++axis) {
      const __m512d origin = _mm512_set1_pd(origin_[axis]);
      from[axis] = _mm512_cvtpd_ps(_mm512_add_pd(origin, _mm512_mul_pd(t_from, direction[axis])));
      to[axis] = _mm512_cvtpd_ps(_mm512_add_pd(origin, _mm512_mul_pd(t_to, direction[axis])));
    }
    WideStart start;
    StartDdaWide(from, to, s.resolution, s.resolution_factor, s.stride, s.index_offset, &start);
    for (int axis = 0; axis < 3; ++axis) {
      // The segment lies in the workspace, its ends within rounding: every key it reaches is in
      // the grid's ring or inside, which the walker's indexing relies on.
      const __m256i low = _mm256_set1_epi32(s.workspace_min[axis] - 1);
      const __m256i high = _mm256_set1_epi32(s.workspace_max[axis] + 1);
      const __m256i least = _mm256_min_epi32(start.key[axis], start.end[axis]);
      const __m256i most = _mm256_max_epi32(start.key[axis], start.end[axis]);
      if ((_mm256_mask_cmplt_epi32_mask(inside, least, low) |
           _mm256_mask_cmpgt_epi32_mask(inside, most, high)) != 0) {
        throw std::logic_error("fast engine: a ray's ends left the workspace grid");
      }
    }
    // The rays that walk, packed at the back of the queue.
    const __mmask8 walks = __mmask8(inside & ~start.single);
    const std::size_t at = w.count;
    // Their ray numbers, from the candidates (past the end: anything, masked off).
    alignas(64) std::int64_t numbers[8];
    for (int lane = 0; lane < 8; ++lane) {
      numbers[lane] = first + k + std::size_t(lane) < candidates_->size()
                          ? std::int64_t((*candidates_)[first + k + std::size_t(lane)])
                          : 0;
    }
    _mm512_storeu_si512(&w.ray[at], _mm512_maskz_compress_epi64(walks, _mm512_load_si512(numbers)));
    _mm512_storeu_si512(&w.index[at], _mm512_maskz_compress_epi64(walks, start.index));
    _mm512_storeu_si512(&w.end_index[at], _mm512_maskz_compress_epi64(walks, start.end_index));
    for (int axis = 0; axis < 3; ++axis) {
      _mm512_storeu_si512(&w.index_step[axis][at],
                          _mm512_maskz_compress_epi64(walks, start.index_step[axis]));
      _mm512_storeu_pd(&w.t_max[axis][at], _mm512_maskz_compress_pd(walks, start.t_max[axis]));
      _mm512_storeu_pd(&w.t_delta[axis][at], _mm512_maskz_compress_pd(walks, start.t_delta[axis]));
    }
    _mm512_storeu_pd(&w.length[at], _mm512_maskz_compress_pd(walks, start.length));
    w.count += unsigned(__builtin_popcount(walks));
    // The others: none (no segment in the workspace), or the one voxel both ends lie in.
    unsigned others = unsigned(valid & ~walks);
    if (others == 0) continue;
    alignas(64) std::int64_t end_index[8];
    _mm512_store_si512(end_index, start.end_index);
    while (others != 0) {
      const int lane = __builtin_ctz(others);
      others &= others - 1;
      const std::size_t ray = std::size_t(numbers[lane]);
      TracedRay& traced = trace_->rays[ray];
      scratch_->ray_lane[ray] = TraceScratch::kDirect;
      traced.begin = direct_;
      if ((inside >> lane) & 1) {
        const std::uint8_t voxel_class = grid_.classes[std::size_t(end_index[lane])];
        if (voxel_class != kRingWalkClass) {
          direct[direct_++] = TracedVoxel{std::uint32_t(end_index[lane]), VoxelClass(voxel_class)};
          traced.hit_occupied = VoxelClass(voxel_class) == VoxelClass::kOccupied;
        }
      }
      traced.end = direct_;
    }
  }
}

void WideViewTracer::Grow(unsigned lanes, std::uint64_t* base, std::uint64_t* out,
                          std::uint64_t* out_limit) {
  while (lanes != 0) {
    const int lane = __builtin_ctz(lanes);
    lanes &= lanes - 1;
    std::vector<TracedVoxel>& records = scratch_->lane_records[lane];
    const std::uint64_t used = out[lane] - base[lane];
    records.resize(2 * records.size());
    base[lane] = reinterpret_cast<std::uint64_t>(records.data());
    out[lane] = base[lane] + used;
    out_limit[lane] = OutLimit(lane);
  }
}

void WideViewTracer::Run() {
  if (trace_->stopped) return;  // stopped while the buffers grew
  // The lanes' state (a lane's bit in `fresh` when its ray was just loaded: its first key is
  // recorded before any step), each lane's ray and where its records begin.
  WideLanes lanes;
  lanes.Clear();
  __m512i ray = _mm512_setzero_si512(), begin = ray;
  alignas(64) std::uint64_t base_lanes[8], out_lanes[8], limit_lanes[8];
  for (int lane = 0; lane < 8; ++lane) {
    base_lanes[lane] = reinterpret_cast<std::uint64_t>(scratch_->lane_records[lane].data());
    out_lanes[lane] = base_lanes[lane];
    limit_lanes[lane] = OutLimit(lane);
  }
  __m512i base = _mm512_load_si512(base_lanes);
  lanes.out = base;
  __m512i out_limit = _mm512_load_si512(limit_lanes);
  const __m512i low_byte = _mm512_set1_epi64(0xFF);
  const __m512i occupied = _mm512_set1_epi64(std::int64_t(VoxelClass::kOccupied));
  const __m512i record_step = _mm512_set1_epi64(8);
  const __m512i lane_tags = _mm512_set_epi64(7ll << 32, 6ll << 32, 5ll << 32, 4ll << 32, 3ll << 32,
                                             2ll << 32, 1ll << 32, 0);
  const __m512i hit_tag = _mm512_set1_epi64(1ll << 40);
  const std::uint8_t* classes = grid_.classes;
  WalkingRays& w = walking_;
  std::uint64_t* tags = scratch_->finished_rays.data();
  std::uint64_t* spans = tags + ray_count_ + 8;
  __mmask8 fresh = 0, need = 0xFF, pending_hit = 0;
  for (;;) {
    if (need != 0) {
      // The lanes whose rays ended take the next ones waiting.
      const unsigned wanted = unsigned(__builtin_popcount(need));
      while (w.count - w.cursor < wanted && set_up_ < candidates_->size()) {
        // Polled between batches: a stop drains the lanes and leaves the trace partial.
        if (stop_ != nullptr && ++batches_ % 64 == 0 && !PollStop(*stop_).ok()) {
          trace_->stopped = true;
          set_up_ = candidates_->size();
          break;
        }
        // What this view recorded (not what earlier views left allocated), three times: the
        // layout copies the records, and a lane may double once more while the lanes drain.
        if (trace_->max_voxels != 0) {
          _mm512_store_si512(base_lanes, base);
          _mm512_store_si512(out_lanes, lanes.out);
        }
        if (trace_->max_voxels != 0 &&
            trace_->PassesAllowance(3 * RecordedVoxels(base_lanes, out_lanes))) {
          set_up_ = candidates_->size();
          break;
        }
        SetUpBatch();
      }
      unsigned take = need;
      const std::size_t waiting = w.count - w.cursor;
      if (waiting < wanted) {  // the view's last rays: some lanes go idle
        take = 0;
        unsigned rest = need;
        for (std::size_t i = 0; i < waiting; ++i) {
          take |= rest & -rest;
          rest &= rest - 1;
        }
      }
      const __mmask8 load = __mmask8(take);
      const std::size_t at = w.cursor;
      ray = _mm512_mask_expandloadu_epi64(ray, load, &w.ray[at]);
      lanes.index = _mm512_mask_expandloadu_epi64(lanes.index, load, &w.index[at]);
      lanes.end = _mm512_mask_expandloadu_epi64(lanes.end, load, &w.end_index[at]);
      lanes.index_step_x =
          _mm512_mask_expandloadu_epi64(lanes.index_step_x, load, &w.index_step[0][at]);
      lanes.index_step_y =
          _mm512_mask_expandloadu_epi64(lanes.index_step_y, load, &w.index_step[1][at]);
      lanes.index_step_z =
          _mm512_mask_expandloadu_epi64(lanes.index_step_z, load, &w.index_step[2][at]);
      lanes.t_max_x = _mm512_mask_expandloadu_pd(lanes.t_max_x, load, &w.t_max[0][at]);
      lanes.t_max_y = _mm512_mask_expandloadu_pd(lanes.t_max_y, load, &w.t_max[1][at]);
      lanes.t_max_z = _mm512_mask_expandloadu_pd(lanes.t_max_z, load, &w.t_max[2][at]);
      lanes.t_delta_x = _mm512_mask_expandloadu_pd(lanes.t_delta_x, load, &w.t_delta[0][at]);
      lanes.t_delta_y = _mm512_mask_expandloadu_pd(lanes.t_delta_y, load, &w.t_delta[1][at]);
      lanes.t_delta_z = _mm512_mask_expandloadu_pd(lanes.t_delta_z, load, &w.t_delta[2][at]);
      lanes.length = _mm512_mask_expandloadu_pd(lanes.length, load, &w.length[at]);
      w.cursor += unsigned(__builtin_popcount(take));
      const __mmask8 full = _mm512_mask_cmpgt_epu64_mask(load, lanes.out, out_limit);
      if (full != 0) {  // rare: a lane's buffer may not hold a whole ray more
        _mm512_store_si512(base_lanes, base);
        _mm512_store_si512(out_lanes, lanes.out);
        _mm512_store_si512(limit_lanes, out_limit);
        Grow(full, base_lanes, out_lanes, limit_lanes);
        base = _mm512_load_si512(base_lanes);
        lanes.out = _mm512_load_si512(out_lanes);
        out_limit = _mm512_load_si512(limit_lanes);
      }
      begin = _mm512_mask_mov_epi64(begin, load,
                                    _mm512_srli_epi64(_mm512_sub_epi64(lanes.out, base), 3));
      lanes.active = __mmask8((lanes.active & ~need) | load);
      fresh = load;
      if (lanes.active == 0) break;
    }
    // computeRayKeys' step (fresh lanes stay); an ended ray's end voxel is listed by RayKeys.
    // Every active lane records its cell, ring cells too: a ray's cells in the workspace are one
    // run (each axis moves one way only), so the ring's are a prefix and a suffix of its records,
    // trimmed when the view is laid out. That keeps the record pointers free of the class gather.
    const __mmask8 ended = lanes.Step(__mmask8(lanes.active & ~fresh));
    const __m512i cell = _mm512_mask_mov_epi64(lanes.index, ended, lanes.end);
    const __m512i cell_class = _mm512_and_si512(
        _mm512_mask_i64gather_epi64(_mm512_setzero_si512(), lanes.active, cell, classes, 1),
        low_byte);
    _mm512_mask_i64scatter_epi64(nullptr, lanes.active, lanes.out,
                                 _mm512_or_si512(cell, _mm512_slli_epi64(cell_class, 32)), 1);
    lanes.out = _mm512_mask_add_epi64(lanes.out, lanes.active, lanes.out, record_step);
    fresh = 0;
    // A hit on an occupied cell ends its ray a step late, so that the gather's latency does not
    // hold up the next step: the lane walks one cell more, whose record is left out of its span.
    // A hit on a ray's last cell ends with the ray.
    const __mmask8 late = __mmask8(pending_hit & lanes.active);
    const __mmask8 hit = _mm512_mask_cmpeq_epi64_mask(lanes.active, cell_class, occupied);
    need = __mmask8(ended | late);
    pending_hit = __mmask8(hit & ~need);
    if (need != 0) {
      // The log: the ray and its lane (bit 40: it ended on an occupied voxel), then its records'
      // span in the lane's buffer.
      const __mmask8 hit_end = __mmask8(late | (hit & ended));
      const __m512i tag = _mm512_or_si512(_mm512_or_si512(ray, lane_tags),
                                          _mm512_maskz_mov_epi64(hit_end, hit_tag));
      const __m512i span_end = _mm512_mask_sub_epi64(lanes.out, late, lanes.out, record_step);
      const __m512i span = _mm512_or_si512(_mm512_slli_epi64(begin, 32),
                                           _mm512_srli_epi64(_mm512_sub_epi64(span_end, base), 3));
      _mm512_storeu_si512(tags + logged_, _mm512_maskz_compress_epi64(need, tag));
      _mm512_storeu_si512(spans + logged_, _mm512_maskz_compress_epi64(need, span));
      logged_ += unsigned(__builtin_popcount(need));
    }
  }
}

void WideViewTracer::Layout() {
  ViewTrace* trace = trace_;
  const std::uint64_t* tags = scratch_->finished_rays.data();
  const std::uint64_t* spans = tags + trace->rays.size() + 8;
  for (std::size_t i = 0; i < logged_; ++i) {
    const std::size_t ray = tags[i] & 0xFFFFFFFFu;
    const std::uint8_t lane = std::uint8_t((tags[i] >> 32) & 0xFF);
    // The ring's records at either end go: they are not part of the trace.
    const TracedVoxel* records = scratch_->lane_records[lane].data();
    std::uint32_t begin = std::uint32_t(spans[i] >> 32), end = std::uint32_t(spans[i]);
    while (begin < end && std::uint8_t(records[begin].voxel_class) == kRingWalkClass) ++begin;
    while (end > begin && std::uint8_t(records[end - 1].voxel_class) == kRingWalkClass) --end;
    scratch_->ray_lane[ray] = lane;
    trace->rays[ray] = TracedRay{begin, end, ((tags[i] >> 40) & 1) != 0};
  }
  // The rays' records, laid out one after the other in sensor order.
  std::size_t total = 0;
  for (const TracedRay& ray : trace->rays) total += ray.end - ray.begin;
  trace->voxels.resize(total);  // overwritten below: only growth is value-initialised
  TracedVoxel* out = trace->voxels.data();
  std::uint32_t cursor = 0;
  for (std::size_t i = 0; i < trace->rays.size(); ++i) {
    TracedRay& ray = trace->rays[i];
    const TracedVoxel* records = scratch_->lane_records[scratch_->ray_lane[i]].data();
    const std::uint32_t length = ray.end - ray.begin;
    // Eight records (64 bytes) a move: a ray's span is a few records, where a call to memmove
    // would cost more than the copy.
    static_assert(sizeof(TracedVoxel) == 8);
    const TracedVoxel* from = records + ray.begin;
    TracedVoxel* to = out + cursor;
    std::uint32_t k = 0;
    for (; k + 8 <= length; k += 8) _mm512_storeu_si512(to + k, _mm512_loadu_si512(from + k));
    if (k < length) {
      const __mmask8 rest = __mmask8((1u << (length - k)) - 1);
      _mm512_mask_storeu_epi64(to + k, rest, _mm512_maskz_loadu_epi64(rest, from + k));
    }
    ray.begin = cursor;
    cursor += length;
    ray.end = cursor;
  }
}

class Avx512ViewWalker final : public ViewWalker {
 public:
  explicit Avx512ViewWalker(const ViewWalkSetUp& set_up)
      : set_up_(set_up), grid_{set_up_, set_up.grid.WalkClassData(), 0} {
    // A ray steps one axis at a time and never back: it records at most the sum of the padded
    // grid's spans plus one cells, and the end voxel and a late hit's extra cell may come on top.
    grid_.max_ray_voxels = 3;
    for (int axis = 0; axis < 3; ++axis) {
      grid_.max_ray_voxels +=
          std::uint32_t(set_up.workspace_max[axis] - set_up.workspace_min[axis] + 3);
    }
  }

  void Trace(const Pose& sensor_pose, RowBand band, ViewTrace* trace,
             const StopCheck* stop) const override {
    std::unique_ptr<TraceScratch> scratch = TakeScratch();
    WideViewTracer tracer(grid_, sensor_pose, band, scratch.get(), trace, stop);
    tracer.Run();
    if (!trace->stopped) tracer.Layout();
    GiveBack(std::move(scratch));
  }

 private:
  // The scratch of the views being traced comes from a free list shared by every walker, so that
  // one plan after another reuses the buffers (and their pages): as many as trace at once.
  static std::mutex& ScratchMutex() {
    static std::mutex mutex;
    return mutex;
  }
  static std::vector<std::unique_ptr<TraceScratch>>& FreeScratch() {
    static std::vector<std::unique_ptr<TraceScratch>> free;
    return free;
  }
  static std::unique_ptr<TraceScratch> TakeScratch() {
    std::lock_guard<std::mutex> lock(ScratchMutex());
    std::vector<std::unique_ptr<TraceScratch>>& free = FreeScratch();
    if (free.empty()) return std::make_unique<TraceScratch>();
    std::unique_ptr<TraceScratch> scratch = std::move(free.back());
    free.pop_back();
    return scratch;
  }

 public:
  static void ReleaseScratch() {
    std::vector<std::unique_ptr<TraceScratch>> gone;
    std::lock_guard<std::mutex> lock(ScratchMutex());
    gone.swap(FreeScratch());
  }

 private:
  static void GiveBack(std::unique_ptr<TraceScratch> scratch) {
    // Kept up to the planner's own cap (512 MiB a set): a 640x480 view at 5 mm needs 80 to 150
    // MiB, and a scratch thrown away is regrown by doubling from fresh pages on every view, which
    // doubled that plan's time (page faults; how many depends on where glibc puts the blocks).
    // A huge sensor's buffers are still not held for good, and the server's janitor frees what is
    // kept once no session is left (ReleaseBuffers).
    constexpr std::size_t kRetainedBytes = std::size_t(512) << 20;
    std::size_t bytes = scratch->ray_lane.capacity() +
                        scratch->finished_rays.capacity() * sizeof(std::uint64_t) +
                        scratch->candidate_rays.capacity() * sizeof(std::uint32_t);
    for (const std::vector<TracedVoxel>& records : scratch->lane_records) {
      bytes += records.capacity() * sizeof(TracedVoxel);
    }
    if (bytes > kRetainedBytes) return;
    std::lock_guard<std::mutex> lock(ScratchMutex());
    FreeScratch().push_back(std::move(scratch));
  }

  ViewWalkSetUp set_up_;
  WideGrid grid_;
};

}  // namespace

std::unique_ptr<ViewWalker> MakeAvx512ViewWalker(const ViewWalkSetUp& set_up) {
  return std::make_unique<Avx512ViewWalker>(set_up);
}

void ReleaseAvx512ViewBuffers() { Avx512ViewWalker::ReleaseScratch(); }

}  // namespace vantage::internal
