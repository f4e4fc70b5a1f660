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
  // A ray steps one axis at a time and never back: it records at most the sum of the workspace's
  // spans plus one voxels, and the end voxel may come on top.
  max_ray_voxels_ = 2;
  for (int axis = 0; axis < 3; ++axis) {
    max_ray_voxels_ += std::uint32_t(workspace_max_[axis] - workspace_min_[axis] + 1);
  }
  // The walker's class array: the ring is stepped over, not recorded; 8 bytes of tail because it
  // reads 8 at a time.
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

static_assert(sizeof(TracedVoxel) == 8 && offsetof(TracedVoxel, voxel_class) == 4,
              "the wide walker writes a TracedVoxel as one word: index, then the class byte");

// One batch of a view's rays, set up eight at a time (clipped to the workspace, then
// computeRayKeys' set-up); one array element per ray.
struct RayBatch {
  static constexpr std::size_t kRays = 128;            // a multiple of 8; the batch stays in L1/L2
  enum Kind : std::uint8_t { kMiss, kSingle, kWalk };  // misses the workspace; one voxel; walks
  alignas(64) double direction[3][kRays];
  alignas(64) std::int64_t index[kRays];
  alignas(64) std::int64_t end_index[kRays];
  alignas(64) std::int64_t index_step[3][kRays];
  alignas(64) double t_max[3][kRays];
  alignas(64) double t_delta[3][kRays];
  alignas(64) double length[kRays];
  Kind kind[kRays];
};

// One view's rays handed to the wide walker: each ray's voxels go to its lane's staging buffer,
// and TraceWide then lays them out ray by ray in sensor order.
class FastTraceClient {
 public:
  FastTraceClient(const FastEngine& engine, const Pose& sensor_pose, ViewTrace* trace)
      : engine_(engine),
        rotation_(sensor_pose.linear()),
        origin_(sensor_pose.translation()),
        rays_(engine.sensor_.rays()),
        trace_(trace) {
    trace->rays.assign(rays_.size(), TracedRay{});
    trace->ray_lane.resize(rays_.size());
    for (int lane = 0; lane < 8; ++lane) {
      std::vector<TracedVoxel>& staging = trace->lane_staging[lane];
      if (staging.size() < 4 * engine.max_ray_voxels_) staging.resize(4 * engine.max_ray_voxels_);
      out_[lane] = staging.data();
    }
    strides_[0] = 1;
    strides_[1] = engine.grid_.Stride(1);
    strides_[2] = engine.grid_.Stride(2);
  }

  __attribute__((noinline)) bool Next(int lane, internal::WideRay* wide) {
    while (next_ray_ < rays_.size()) {
      const std::size_t ray = next_ray_++;
      const std::size_t slot = ray % RayBatch::kRays;
      if (slot == 0) SetUpBatch(ray);
      Reserve(lane);
      current_[lane] = ray;
      trace_->ray_lane[ray] = std::uint8_t(lane);
      trace_->rays[ray].begin = Staged(lane);
      end_index_[lane] = batch_.end_index[slot];
      if (batch_.kind[slot] == RayBatch::kMiss) {
        Finish(lane, /*stopped=*/false, /*with_end=*/false);
        continue;
      }
      if (batch_.kind[slot] == RayBatch::kSingle) {  // both ends in one voxel: RayKeys lists it
        Finish(lane, false, true);
        continue;
      }
      if (Visit(lane, batch_.index[slot])) {  // the first key is occupied
        Finish(lane, true, false);
        continue;
      }
      wide->index = batch_.index[slot];
      wide->end_index = batch_.end_index[slot];
      for (int axis = 0; axis < 3; ++axis) {
        wide->index_step[axis] = batch_.index_step[axis][slot];
        wide->t_max[axis] = batch_.t_max[axis][slot];
        wide->t_delta[axis] = batch_.t_delta[axis][slot];
      }
      wide->length = batch_.length[slot];
      wide->out = reinterpret_cast<std::uint64_t*>(out_[lane]);
      return true;
    }
    return false;
  }

  void Done(int lane, bool stopped, std::uint64_t* out) {
    out_[lane] = reinterpret_cast<TracedVoxel*>(out);
    Finish(lane, stopped, !stopped);
  }

 private:
  // The directions of the batch's rays, by the same Eigen expression as the reference engine's
  // (so compiled without AVX-512); the tail of the last group of eight is zero.
  __attribute__((noinline)) void Directions(std::size_t first, std::size_t count) {
    for (std::size_t k = 0; k < RayBatch::kRays; ++k) {
      Vec3 direction = Vec3::Zero();
      if (k < count) direction = rotation_ * rays_[first + k];
      for (int axis = 0; axis < 3; ++axis) batch_.direction[axis][k] = direction[axis];
    }
  }

  // RaySegment, then StartDda and ToWideRay, for the batch that begins at ray `first`: the same
  // operations as the scalar functions in the same order, eight rays per step.
  __attribute__((noinline, target("avx512f,avx512dq,avx512vl"))) void SetUpBatch(
      std::size_t first) {
    const std::size_t count = std::min(RayBatch::kRays, rays_.size() - first);
    Directions(first, count);
    const Box& bounds = engine_.workspace_bounds_;
    const double inset = 1e-6 * engine_.resolution_;
    const __m512d inset_v = _mm512_set1_pd(inset);
    for (std::size_t k = 0; k < count; k += 8) {
      __m512d direction[3];
      for (int axis = 0; axis < 3; ++axis)
        direction[axis] = _mm512_load_pd(&batch_.direction[axis][k]);
      // Box::ClipRay; a lane's bit leaves `inside` where the scalar code returns false.
      __mmask8 inside = count - k >= 8 ? 0xFF : __mmask8((1u << (count - k)) - 1);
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
        __m512d t0 = _mm512_mul_pd(_mm512_set1_pd(bounds.min[axis] - origin_[axis]), inv);
        __m512d t1 = _mm512_mul_pd(_mm512_set1_pd(bounds.max[axis] - origin_[axis]), inv);
        const __mmask8 swap = _mm512_cmp_pd_mask(t0, t1, _CMP_GT_OQ);
        const __m512d near = _mm512_mask_mov_pd(t0, swap, t1);
        const __m512d far = _mm512_mask_mov_pd(t1, swap, t0);
        lo = _mm512_mask_mov_pd(lo, _mm512_mask_cmp_pd_mask(crossing, lo, near, _CMP_LT_OQ), near);
        hi = _mm512_mask_mov_pd(hi, _mm512_mask_cmp_pd_mask(crossing, far, hi, _CMP_LT_OQ), far);
        inside = __mmask8(inside & ~_mm512_mask_cmp_pd_mask(crossing, lo, hi, _CMP_GT_OQ));
      }
      // RaySegment: too short a segment is none; its ends, inset, as floats.
      inside = __mmask8(inside & ~_mm512_cmp_pd_mask(_mm512_sub_pd(hi, lo),
                                                     _mm512_set1_pd(2 * inset), _CMP_LE_OQ));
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
        // The segment lies in the workspace, its ends within rounding: every key it reaches is
        // in the grid's ring or inside, which the walker's indexing relies on.
        const __m256i low = _mm256_set1_epi32(engine_.workspace_min_[axis] - 1);
        const __m256i high = _mm256_set1_epi32(engine_.workspace_max_[axis] + 1);
        const __m256i least = _mm256_min_epi32(start.key[axis], start.end[axis]);
        const __m256i most = _mm256_max_epi32(start.key[axis], start.end[axis]);
        if ((_mm256_mask_cmplt_epi32_mask(inside, least, low) |
             _mm256_mask_cmpgt_epi32_mask(inside, most, high)) != 0) {
          throw std::logic_error("fast engine: a ray's ends left the workspace grid");
        }
        _mm512_store_si512(&batch_.index_step[axis][k], start.index_step[axis]);
        _mm512_store_pd(&batch_.t_max[axis][k], start.t_max[axis]);
        _mm512_store_pd(&batch_.t_delta[axis][k], start.t_delta[axis]);
      }
      _mm512_store_si512(&batch_.index[k], start.index);
      _mm512_store_si512(&batch_.end_index[k], start.end_index);
      _mm512_store_pd(&batch_.length[k], start.length);
      for (int lane = 0; lane < 8; ++lane) {
        batch_.kind[k + lane] = ((inside >> lane) & 1) == 0    ? RayBatch::kMiss
                                : ((start.single >> lane) & 1) ? RayBatch::kSingle
                                                               : RayBatch::kWalk;
      }
    }
  }

  std::uint32_t Staged(int lane) const {
    return std::uint32_t(out_[lane] - trace_->lane_staging[lane].data());
  }
  // Room for one more whole ray in the lane's buffer.
  void Reserve(int lane) {
    std::vector<TracedVoxel>& staging = trace_->lane_staging[lane];
    const std::size_t used = Staged(lane);
    if (staging.size() - used < engine_.max_ray_voxels_) {
      staging.resize(2 * staging.size());
      out_[lane] = staging.data() + used;
    }
  }
  // Records the cell if it lies in the workspace; true if it is occupied.
  bool Visit(int lane, std::int64_t index) {
    const std::uint8_t voxel_class = engine_.wide_classes_[std::size_t(index)];
    if (voxel_class == internal::kNoClass) return false;
    *out_[lane]++ = TracedVoxel{std::uint32_t(index), VoxelClass(voxel_class)};
    return VoxelClass(voxel_class) == VoxelClass::kOccupied;
  }
  // The lane's ray ends; RayKeys appends the end voxel unless an occupied one stopped it.
  void Finish(int lane, bool stopped, bool with_end) {
    TracedRay& ray = trace_->rays[current_[lane]];
    if (with_end) stopped = Visit(lane, end_index_[lane]);
    ray.hit_occupied = stopped;
    ray.end = Staged(lane);
  }

  const FastEngine& engine_;
  const Eigen::Matrix3d rotation_;
  const Vec3 origin_;
  const std::vector<Vec3>& rays_;
  ViewTrace* trace_;
  std::int64_t strides_[3];
  std::size_t next_ray_ = 0;
  TracedVoxel* out_[8];
  std::size_t current_[8] = {};
  std::int64_t end_index_[8] = {};
  RayBatch batch_;
};

void FastEngine::TraceWide(const Pose& sensor_pose, ViewTrace* trace) const {
  FastTraceClient client(*this, sensor_pose, trace);
  internal::WalkRaysWide(wide_classes_.data(), std::uint8_t(VoxelClass::kOccupied), client);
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
