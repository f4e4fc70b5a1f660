#include "vantage/visibility.h"

#include <octomap/octomap_types.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>

#include "ray_walk.h"

namespace vantage {
namespace {

Box WorkspaceBounds(const PartialModel& model) {
  const Vec3 half = Vec3::Constant(0.5 * model.resolution());
  return Box{model.CenterOf(model.workspace_keys().min) - half,
             model.CenterOf(model.workspace_keys().max) + half};
}

}  // namespace

const char* EngineKindName(EngineKind kind) {
  return kind == EngineKind::kReference ? "reference" : "fast";
}

StatusOr<EngineKind> EngineKindFromName(const std::string& name) {
  if (name == "reference") return EngineKind::kReference;
  if (name == "fast") return EngineKind::kFast;
  return Status::InvalidArgument("engine must be one of: reference, fast; got '" + name + "'");
}

bool RaySegment(const Vec3& origin, const Vec3& direction, const Box& bounds, double min_depth,
                double max_depth, double resolution, Vec3* from, Vec3* to) {
  const double inset = 1e-6 * resolution;
  double t_near = min_depth;
  double t_far = max_depth;
  if (!bounds.ClipRay(origin, direction, &t_near, &t_far) || t_far - t_near <= 2 * inset) {
    return false;
  }
  *from = origin + (t_near + inset) * direction;
  *to = origin + (t_far - inset) * direction;
  return true;
}

ReferenceEngine::ReferenceEngine(const WorkspaceGrid& grid, const Sensor& sensor)
    : grid_(grid), sensor_(sensor), workspace_bounds_(WorkspaceBounds(grid.model())) {}

void ReferenceEngine::Trace(const Pose& sensor_pose, ViewTrace* trace) const {
  trace->Clear();
  const PartialModel& model = grid_.model();
  const Vec3 origin = sensor_pose.translation();
  std::vector<VoxelKey> keys;
  trace->rays.reserve(sensor_.rays().size());
  for (const Vec3& sensor_ray : sensor_.rays()) {
    const Vec3 direction = sensor_pose.linear() * sensor_ray;
    TracedRay ray;
    ray.begin = static_cast<std::uint32_t>(trace->voxels.size());
    Vec3 from, to;
    if (RaySegment(origin, direction, workspace_bounds_, sensor_.config().min_depth,
                   sensor_.config().max_depth, model.resolution(), &from, &to) &&
        model.RayKeys(from, to, &keys)) {
      for (const VoxelKey& key : keys) {
        if (!model.InWorkspace(key)) continue;
        const VoxelClass voxel_class = model.Classify(key);  // a tree search
        trace->voxels.push_back({grid_.Index(key), voxel_class});
        if (voxel_class == VoxelClass::kOccupied) {
          ray.hit_occupied = true;
          break;
        }
      }
    }
    ray.end = static_cast<std::uint32_t>(trace->voxels.size());
    trace->rays.push_back(ray);
  }
}

FastEngine::FastEngine(const WorkspaceGrid& grid, const Sensor& sensor, bool allow_simd)
    : grid_(grid),
      sensor_(sensor),
      workspace_bounds_(WorkspaceBounds(grid.model())),
      workspace_min_(grid.model().workspace_keys().min),
      workspace_max_(grid.model().workspace_keys().max),
      resolution_(grid.model().resolution()),
      resolution_factor_(1.0 / grid.model().resolution()),
      wide_(allow_simd && internal::WideWalkAvailable()) {
  const VoxelKey origin = grid.KeyAt(0);
  index_offset_ =
      -(std::int64_t(origin[0]) + origin[1] * grid.Stride(1) + origin[2] * grid.Stride(2));
  if (!wide_) return;
  // A ray steps one axis at a time and never back: it records at most the sum of the padded
  // grid's spans plus one cells, and the end voxel and a late hit's extra cell may come on top.
  max_ray_voxels_ = 3;
  for (int axis = 0; axis < 3; ++axis) {
    max_ray_voxels_ += std::uint32_t(workspace_max_[axis] - workspace_min_[axis] + 3);
  }
  // The walker's class array: the ring's cells are marked, to be trimmed from the records; 8 bytes
  // of tail because it reads 8 at a time.
  wide_classes_.assign(grid.size() + 8, internal::kNoClass);
  for (const std::uint32_t index : grid.WorkspaceIndices()) {
    wide_classes_[index] = std::uint8_t(grid.Class(index));
  }
}

bool FastEngine::uses_simd() const { return wide_; }

void FastEngine::Trace(const Pose& sensor_pose, ViewTrace* trace) const {
  if (wide_) {
    TraceWide(sensor_pose, trace);
  } else {
    TraceScalar(sensor_pose, trace);
  }
}

#if VANTAGE_HAS_WIDE_WALK

// As in ray_walk.h: GCC 12 flags the intrinsics' own _mm512_undefined_* operands.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

static_assert(sizeof(TracedVoxel) == 8 && offsetof(TracedVoxel, voxel_class) == 4,
              "the wide walker writes a TracedVoxel as one word: index, then the class byte");

namespace {

constexpr int kDirectBuffer =
    8;  // lane_staging[8]: rays that miss the workspace or cover one voxel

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

}  // namespace

// Traces one view eight rays at a time. Each lane takes the next ray as soon as its own ends; its
// records go to its staging buffer, and a log of finished rays says where each ray's are, so that
// TraceWide can lay them out in sensor order. The first key and the end voxel are walked in the
// lanes too (a fresh lane records its key without stepping; an ended lane records the end voxel),
// so no lane leaves the vector loop for a ray's bookkeeping.
class WideViewTracer {
 public:
  WideViewTracer(const FastEngine& engine, const Pose& sensor_pose, ViewTrace* trace)
      : engine_(engine),
        rotation_(sensor_pose.linear()),
        origin_(sensor_pose.translation()),
        rays_(engine.sensor_.rays()),
        trace_(trace) {
    trace->rays.assign(rays_.size(), TracedRay{});
    trace->ray_lane.resize(rays_.size());
    trace->finished_rays.resize(2 * (rays_.size() + 8));
    for (int lane = 0; lane < 8; ++lane) {
      std::vector<TracedVoxel>& staging = trace->lane_staging[lane];
      if (staging.size() < 4 * engine.max_ray_voxels_) staging.resize(4 * engine.max_ray_voxels_);
    }
    std::vector<TracedVoxel>& direct = trace->lane_staging[kDirectBuffer];
    if (direct.size() < rays_.size()) direct.resize(rays_.size());
    strides_[0] = 1;
    strides_[1] = engine.grid_.Stride(1);
    strides_[2] = engine.grid_.Stride(2);
  }

  // Walks the view's rays; then logged() rays are in finished_rays: their tags (the ray in the
  // low 32 bits, its lane above, bit 40 when it ended on an occupied voxel), then, rays.size() + 8
  // words on, their spans in the lane's buffer (begin in the high 32 bits, end in the low).
  __attribute__((target("avx512f,avx512dq,avx512vl"))) void Run();
  std::size_t logged() const { return logged_; }

 private:
  // The directions of rays [first, first + count), by the same Eigen expression as the reference
  // engine's (so compiled without AVX-512); the rest of the batch is zero.
  __attribute__((noinline)) void Directions(std::size_t first, std::size_t count) {
    for (std::size_t k = 0; k < WalkingRays::kBatch; ++k) {
      Vec3 direction = Vec3::Zero();
      if (k < count) direction = rotation_ * rays_[first + k];
      for (int axis = 0; axis < 3; ++axis) walking_.direction[axis][k] = direction[axis];
    }
  }

  __attribute__((noinline, target("avx512f,avx512dq,avx512vl"))) void SetUpBatch();
  __attribute__((noinline)) void Grow(unsigned lanes, std::uint64_t* base, std::uint64_t* out,
                                      std::uint64_t* out_limit);
  // The address past which a lane's buffer may not hold a whole ray.
  std::uint64_t OutLimit(int lane) const {
    const std::vector<TracedVoxel>& staging = trace_->lane_staging[lane];
    return reinterpret_cast<std::uint64_t>(staging.data() +
                                           (staging.size() - engine_.max_ray_voxels_));
  }

  const FastEngine& engine_;
  const Eigen::Matrix3d rotation_;
  const Vec3 origin_;
  const std::vector<Vec3>& rays_;
  ViewTrace* trace_;
  std::int64_t strides_[3];
  std::size_t set_up_ = 0;    // rays set up so far
  std::uint32_t direct_ = 0;  // records in the direct buffer
  std::size_t logged_ = 0;    // rays in the walk's log
  WalkingRays walking_;
};

// RaySegment, then StartDda and ToWideRay, for the next batch of rays: the same operations as the
// scalar functions in the same order. Rays that walk are packed behind those still waiting; the
// others are finished here.
void WideViewTracer::SetUpBatch() {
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
  const std::size_t count = std::min(WalkingRays::kBatch, rays_.size() - first);
  set_up_ += count;
  Directions(first, count);
  const Box& bounds = engine_.workspace_bounds_;
  const double inset = 1e-6 * engine_.resolution_;
  const __m512d inset_v = _mm512_set1_pd(inset);
  const __m512i lane_numbers = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  std::vector<TracedVoxel>& direct = trace_->lane_staging[kDirectBuffer];
  for (std::size_t k = 0; k < count; k += 8) {
    __m512d direction[3];
    for (int axis = 0; axis < 3; ++axis) direction[axis] = _mm512_load_pd(&w.direction[axis][k]);
    // Box::ClipRay; a lane's bit leaves `inside` where the scalar code returns false.
    const __mmask8 valid = count - k >= 8 ? 0xFF : __mmask8((1u << (count - k)) - 1);
    __mmask8 inside = valid;
    __m512d lo = _mm512_set1_pd(engine_.sensor_.config().min_depth);
    __m512d hi = _mm512_set1_pd(engine_.sensor_.config().max_depth);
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
    internal::WideStart start;
    internal::StartDdaWide(from, to, engine_.resolution_, engine_.resolution_factor_, strides_,
                           engine_.index_offset_, &start);
    for (int axis = 0; axis < 3; ++axis) {
      // The segment lies in the workspace, its ends within rounding: every key it reaches is in
      // the grid's ring or inside, which the walker's indexing relies on.
      const __m256i low = _mm256_set1_epi32(engine_.workspace_min_[axis] - 1);
      const __m256i high = _mm256_set1_epi32(engine_.workspace_max_[axis] + 1);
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
    _mm512_storeu_si512(
        &w.ray[at],
        _mm512_maskz_compress_epi64(
            walks, _mm512_add_epi64(_mm512_set1_epi64(std::int64_t(first + k)), lane_numbers)));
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
      const std::size_t ray = first + k + std::size_t(lane);
      TracedRay& traced = trace_->rays[ray];
      trace_->ray_lane[ray] = kDirectBuffer;
      traced.begin = direct_;
      if ((inside >> lane) & 1) {
        const std::uint8_t voxel_class = engine_.wide_classes_[std::size_t(end_index[lane])];
        if (voxel_class != internal::kNoClass) {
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
    std::vector<TracedVoxel>& staging = trace_->lane_staging[lane];
    const std::uint64_t used = out[lane] - base[lane];
    staging.resize(2 * staging.size());
    base[lane] = reinterpret_cast<std::uint64_t>(staging.data());
    out[lane] = base[lane] + used;
    out_limit[lane] = OutLimit(lane);
  }
}

void WideViewTracer::Run() {
  // The lanes' state (a lane's bit in `fresh` when its ray was just loaded: its first key is
  // recorded before any step), each lane's ray and where its records begin.
  internal::WideLanes lanes;
  lanes.m0 = lanes.m1 = lanes.m2 = lanes.d0 = lanes.d1 = lanes.d2 = lanes.limit =
      _mm512_setzero_pd();
  lanes.index = lanes.end = lanes.q0 = lanes.q1 = lanes.q2 = _mm512_setzero_si512();
  lanes.active = 0;
  __m512i ray = _mm512_setzero_si512(), begin = ray;
  alignas(64) std::uint64_t base_lanes[8], out_lanes[8], limit_lanes[8];
  for (int lane = 0; lane < 8; ++lane) {
    base_lanes[lane] = reinterpret_cast<std::uint64_t>(trace_->lane_staging[lane].data());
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
  const std::uint8_t* classes = engine_.wide_classes_.data();
  WalkingRays& w = walking_;
  std::uint64_t* tags = trace_->finished_rays.data();
  std::uint64_t* spans = tags + rays_.size() + 8;
  __mmask8 fresh = 0, need = 0xFF, pending_hit = 0;
  for (;;) {
    if (need != 0) {
      // The lanes whose rays ended take the next ones waiting.
      const unsigned wanted = unsigned(__builtin_popcount(need));
      while (w.count - w.cursor < wanted && set_up_ < rays_.size()) SetUpBatch();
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
      lanes.q0 = _mm512_mask_expandloadu_epi64(lanes.q0, load, &w.index_step[0][at]);
      lanes.q1 = _mm512_mask_expandloadu_epi64(lanes.q1, load, &w.index_step[1][at]);
      lanes.q2 = _mm512_mask_expandloadu_epi64(lanes.q2, load, &w.index_step[2][at]);
      lanes.m0 = _mm512_mask_expandloadu_pd(lanes.m0, load, &w.t_max[0][at]);
      lanes.m1 = _mm512_mask_expandloadu_pd(lanes.m1, load, &w.t_max[1][at]);
      lanes.m2 = _mm512_mask_expandloadu_pd(lanes.m2, load, &w.t_max[2][at]);
      lanes.d0 = _mm512_mask_expandloadu_pd(lanes.d0, load, &w.t_delta[0][at]);
      lanes.d1 = _mm512_mask_expandloadu_pd(lanes.d1, load, &w.t_delta[1][at]);
      lanes.d2 = _mm512_mask_expandloadu_pd(lanes.d2, load, &w.t_delta[2][at]);
      lanes.limit = _mm512_mask_expandloadu_pd(lanes.limit, load, &w.length[at]);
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

void FastEngine::TraceWide(const Pose& sensor_pose, ViewTrace* trace) const {
  WideViewTracer tracer(*this, sensor_pose, trace);
  tracer.Run();
  const std::uint64_t* tags = trace->finished_rays.data();
  const std::uint64_t* spans = tags + trace->rays.size() + 8;
  for (std::size_t i = 0; i < tracer.logged(); ++i) {
    const std::size_t ray = tags[i] & 0xFFFFFFFFu;
    const std::uint8_t lane = std::uint8_t((tags[i] >> 32) & 0xFF);
    // The ring's records at either end go: they are not part of the trace.
    const TracedVoxel* staged = trace->lane_staging[lane].data();
    std::uint32_t begin = std::uint32_t(spans[i] >> 32), end = std::uint32_t(spans[i]);
    while (begin < end && std::uint8_t(staged[begin].voxel_class) == internal::kNoClass) ++begin;
    while (end > begin && std::uint8_t(staged[end - 1].voxel_class) == internal::kNoClass) --end;
    trace->ray_lane[ray] = lane;
    trace->rays[ray] = TracedRay{begin, end, ((tags[i] >> 40) & 1) != 0};
  }
  // The staged rays, laid out one after the other in sensor order.
  std::size_t total = 0;
  for (const TracedRay& ray : trace->rays) total += ray.end - ray.begin;
  trace->voxels.resize(total);  // overwritten below: only growth is value-initialised
  TracedVoxel* out = trace->voxels.data();
  std::uint32_t cursor = 0;
  for (std::size_t i = 0; i < trace->rays.size(); ++i) {
    TracedRay& ray = trace->rays[i];
    const TracedVoxel* staged = trace->lane_staging[trace->ray_lane[i]].data();
    const std::uint32_t length = ray.end - ray.begin;
    std::copy(staged + ray.begin, staged + ray.end, out + cursor);
    ray.begin = cursor;
    cursor += length;
    ray.end = cursor;
  }
}

#pragma GCC diagnostic pop

#else

void FastEngine::TraceWide(const Pose& sensor_pose, ViewTrace* trace) const {
  TraceScalar(sensor_pose, trace);
}

#endif

void FastEngine::TraceScalar(const Pose& sensor_pose, ViewTrace* trace) const {
  trace->Clear();
  trace->rays.reserve(sensor_.rays().size());
  const Vec3 origin = sensor_pose.translation();
  constexpr int kMaxVal = 32768;  // OctoMap's tree_max_val for 16 levels
  const std::int64_t stride1 = grid_.Stride(1), stride2 = grid_.Stride(2);
  const std::int64_t index_offset = index_offset_;
  const int min0 = workspace_min_[0], min1 = workspace_min_[1], min2 = workspace_min_[2];
  const unsigned span0 = unsigned(workspace_max_[0] - min0);
  const unsigned span1 = unsigned(workspace_max_[1] - min1);
  const unsigned span2 = unsigned(workspace_max_[2] - min2);
  const VoxelClass* classes = &grid_.ClassData();
  std::vector<TracedVoxel>& voxels = trace->voxels;
  // OctoMap's coordToKey and keyToCoord, in its arithmetic.
  const auto to_key = [this](float coordinate) {
    return int(std::floor(resolution_factor_ * double(coordinate))) + kMaxVal;
  };
  const auto key_to_coord = [this](int key) { return (double(key - kMaxVal) + 0.5) * resolution_; };

  for (const Vec3& sensor_ray : sensor_.rays()) {
    const Vec3 direction_d = sensor_pose.linear() * sensor_ray;
    TracedRay ray;
    ray.begin = static_cast<std::uint32_t>(voxels.size());
    Vec3 from_d, to_d;
    if (!RaySegment(origin, direction_d, workspace_bounds_, sensor_.config().min_depth,
                    sensor_.config().max_depth, resolution_, &from_d, &to_d)) {
      ray.end = ray.begin;
      trace->rays.push_back(ray);
      continue;
    }
    // From here on this mirrors PartialModel::RayKeys, that is OctoMap's computeRayKeys plus the
    // end voxel, operation for operation, so that both visit the same voxels.
    const octomap::point3d from(float(from_d.x()), float(from_d.y()), float(from_d.z()));
    const octomap::point3d to(float(to_d.x()), float(to_d.y()), float(to_d.z()));
    int k0 = to_key(from(0)), k1 = to_key(from(1)), k2 = to_key(from(2));
    const int e0 = to_key(to(0)), e1 = to_key(to(1)), e2 = to_key(to(2));
    bool stopped = false;
    // Records a voxel the way the reference does: workspace voxels only, stop at occupied.
    const auto visit = [&](int x, int y, int z) __attribute__((always_inline)) {
      if (unsigned(x - min0) > span0 || unsigned(y - min1) > span1 || unsigned(z - min2) > span2) {
        return;
      }
      const auto index = static_cast<std::uint32_t>(x + y * stride1 + z * stride2 + index_offset);
      const VoxelClass voxel_class = classes[index];
      voxels.push_back({index, voxel_class});
      stopped = voxel_class == VoxelClass::kOccupied;
    };
    int l0 = k0, l1 = k1, l2 = k2;  // the last key of the list
    const bool single = k0 == e0 && k1 == e1 && k2 == e2;
    if (!single) {
      visit(k0, k1, k2);
      octomap::point3d direction = to - from;
      const float length = float(direction.norm());
      direction /= length;
      int step[3];
      double t_max[3], t_delta[3];
      const int start[3] = {k0, k1, k2};
      for (int i = 0; i < 3; ++i) {
        step[i] = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
        if (step[i] != 0) {
          double border = key_to_coord(start[i]);
          border += float(step[i] * resolution_ * 0.5);
          t_max[i] = (border - from(i)) / direction(i);
          t_delta[i] = resolution_ / std::fabs(direction(i));
        } else {
          t_max[i] = std::numeric_limits<double>::max();
          t_delta[i] = std::numeric_limits<double>::max();
        }
      }
      double m0 = t_max[0], m1 = t_max[1], m2 = t_max[2];
      const double d0 = t_delta[0], d1 = t_delta[1], d2 = t_delta[2];
      const int s0 = step[0], s1 = step[1], s2 = step[2];
      const double limit = length;
      while (!stopped) {
        if (m0 < m1) {
          if (m0 < m2) {
            k0 += s0;
            m0 += d0;
          } else {
            k2 += s2;
            m2 += d2;
          }
        } else if (m1 < m2) {
          k1 += s1;
          m1 += d1;
        } else {
          k2 += s2;
          m2 += d2;
        }
        if (k0 == e0 && k1 == e1 && k2 == e2) break;
        if (std::min(std::min(m0, m1), m2) > limit) break;
        visit(k0, k1, k2);
        l0 = k0, l1 = k1, l2 = k2;
      }
    }
    // RayKeys appends the end voxel when the list does not end on it.
    if (!stopped && (single || l0 != e0 || l1 != e1 || l2 != e2)) visit(e0, e1, e2);
    ray.hit_occupied = stopped;
    ray.end = static_cast<std::uint32_t>(voxels.size());
    trace->rays.push_back(ray);
  }
}

StatusOr<std::unique_ptr<VisibilityEngine>> MakeEngine(EngineKind kind, const WorkspaceGrid& grid,
                                                       const Sensor& sensor) {
  if (kind == EngineKind::kFast) {
    return std::unique_ptr<VisibilityEngine>(std::make_unique<FastEngine>(grid, sensor));
  }
  return std::unique_ptr<VisibilityEngine>(std::make_unique<ReferenceEngine>(grid, sensor));
}

}  // namespace vantage
