// OctoMap's ray traversal (computeRayKeys) on eight rays at once with AVX-512: one ray per lane,
// each lane taking the next ray as soon as its own ends. The choice of axis that a scalar loop
// branches on (and mispredicts about every other voxel) becomes mask arithmetic. The steps are IEEE
// additions and comparisons of the same values in the same order as OctoMap's, so every lane visits
// exactly the keys computeRayKeys lists.
//
// Included only by avx512_walk.cc, which is compiled only for x86-64; the functions carry their own
// target attribute, and callers check the CPU first (Avx512WalkAvailable).
#pragma once

#include <immintrin.h>

#include <cstdint>
#include <limits>

#include "simd/dda.h"
#include "vantage/workspace_grid.h"

namespace vantage::internal {

#define VANTAGE_AVX512_TARGET __attribute__((target("avx512f,avx512dq,avx512vl"), always_inline))

// A ray for the wide walker: positions are linear indices into a box of cells that holds every key
// the ray can reach (the box of its first and end keys), so reaching the end key is reaching its
// index.
struct WideRay {
  std::int64_t index;          // the current (first) key's
  std::int64_t end_index;      // the end key's
  std::int64_t index_step[3];  // step[i] * stride[i]
  double t_max[3];
  double t_delta[3];
  double length;
  double record_from;  // keys entered before this parameter are walked over, not recorded
  std::uint64_t* out;  // where the ray's records go, one 8-byte word a key
};

// Fills `wide` from `ray` for cells with the given strides and offset (index of key k: sum of
// k[i] * stride[i], plus offset).
inline void ToWideRay(const DdaRay& ray, const std::int64_t stride[3], std::int64_t offset,
                      WideRay* wide) {
  wide->index = offset;
  wide->end_index = offset;
  for (int i = 0; i < 3; ++i) {
    wide->index += ray.key[i] * stride[i];
    wide->end_index += ray.end[i] * stride[i];
    wide->index_step[i] = ray.step[i] * stride[i];
    wide->t_max[i] = ray.t_max[i];
    wide->t_delta[i] = ray.t_delta[i];
  }
  wide->length = ray.length;
  wide->record_from = -std::numeric_limits<double>::infinity();
}

// The eight lanes' traversal state, in registers while a walk runs; a lane's bit is in `active`
// while it holds a ray. Per axis: the ray's parameter at the next cell border (t_max), the
// parameter span of one cell (t_delta) and the index change of a step (index_step).
struct WideLanes {
  __m512d t_max_x, t_max_y, t_max_z, t_delta_x, t_delta_y, t_delta_z, length, record_from;
  __m512i index, end, index_step_x, index_step_y, index_step_z, out;
  __mmask8 active;

  VANTAGE_AVX512_TARGET inline void Clear() {
    t_max_x = t_max_y = t_max_z = t_delta_x = t_delta_y = t_delta_z = length = record_from =
        _mm512_setzero_pd();
    index = end = index_step_x = index_step_y = index_step_z = out = _mm512_setzero_si512();
    active = 0;
  }

  // Puts `ray` in `lane`, or with none makes the lane idle.
  VANTAGE_AVX512_TARGET inline void Load(int lane, const WideRay* ray) {
    const __mmask8 bit = __mmask8(1u << lane);
    if (ray == nullptr) {
      active = __mmask8(active & ~bit);
      return;
    }
    active = __mmask8(active | bit);
    index = _mm512_mask_mov_epi64(index, bit, _mm512_set1_epi64(ray->index));
    end = _mm512_mask_mov_epi64(end, bit, _mm512_set1_epi64(ray->end_index));
    index_step_x = _mm512_mask_mov_epi64(index_step_x, bit, _mm512_set1_epi64(ray->index_step[0]));
    index_step_y = _mm512_mask_mov_epi64(index_step_y, bit, _mm512_set1_epi64(ray->index_step[1]));
    index_step_z = _mm512_mask_mov_epi64(index_step_z, bit, _mm512_set1_epi64(ray->index_step[2]));
    out = _mm512_mask_mov_epi64(
        out, bit, _mm512_set1_epi64(std::int64_t(reinterpret_cast<std::intptr_t>(ray->out))));
    t_max_x = _mm512_mask_mov_pd(t_max_x, bit, _mm512_set1_pd(ray->t_max[0]));
    t_max_y = _mm512_mask_mov_pd(t_max_y, bit, _mm512_set1_pd(ray->t_max[1]));
    t_max_z = _mm512_mask_mov_pd(t_max_z, bit, _mm512_set1_pd(ray->t_max[2]));
    t_delta_x = _mm512_mask_mov_pd(t_delta_x, bit, _mm512_set1_pd(ray->t_delta[0]));
    t_delta_y = _mm512_mask_mov_pd(t_delta_y, bit, _mm512_set1_pd(ray->t_delta[1]));
    t_delta_z = _mm512_mask_mov_pd(t_delta_z, bit, _mm512_set1_pd(ray->t_delta[2]));
    length = _mm512_mask_mov_pd(length, bit, _mm512_set1_pd(ray->length));
    record_from = _mm512_mask_mov_pd(record_from, bit, _mm512_set1_pd(ray->record_from));
  }

  // The lanes whose next step enters its voxel at or past record_from.
  VANTAGE_AVX512_TARGET inline __mmask8 RecordsNext() const {
    const __m512d next_border = _mm512_min_pd(_mm512_min_pd(t_max_x, t_max_y), t_max_z);
    return _mm512_cmp_pd_mask(next_border, record_from, _CMP_GE_OQ);
  }

  // DdaRay::Step for the lanes in `moving`. Returns those whose ray ended: on reaching its end key,
  // or past its length (where computeRayKeys stops listing).
  VANTAGE_AVX512_TARGET inline __mmask8 Step(__mmask8 moving) {
    const __mmask8 x_before_y = _mm512_cmp_pd_mask(t_max_x, t_max_y, _CMP_LT_OQ);
    const __mmask8 x_before_z = _mm512_cmp_pd_mask(t_max_x, t_max_z, _CMP_LT_OQ);
    const __mmask8 y_before_z = _mm512_cmp_pd_mask(t_max_y, t_max_z, _CMP_LT_OQ);
    const __mmask8 x_first = __mmask8(x_before_y & x_before_z);
    const __mmask8 y_first = __mmask8(~x_before_y & y_before_z);
    const __mmask8 steps_x = __mmask8(x_first & moving);
    const __mmask8 steps_y = __mmask8(y_first & moving);
    const __mmask8 steps_z = __mmask8(~(x_first | y_first) & moving);
    index = _mm512_mask_add_epi64(index, steps_x, index, index_step_x);
    index = _mm512_mask_add_epi64(index, steps_y, index, index_step_y);
    index = _mm512_mask_add_epi64(index, steps_z, index, index_step_z);
    t_max_x = _mm512_mask_add_pd(t_max_x, steps_x, t_max_x, t_delta_x);
    t_max_y = _mm512_mask_add_pd(t_max_y, steps_y, t_max_y, t_delta_y);
    t_max_z = _mm512_mask_add_pd(t_max_z, steps_z, t_max_z, t_delta_z);
    const __m512d nearest = _mm512_min_pd(_mm512_min_pd(t_max_x, t_max_y), t_max_z);
    return __mmask8(
        (_mm512_cmpeq_epi64_mask(index, end) | _mm512_cmp_pd_mask(nearest, length, _CMP_GT_OQ)) &
        moving);
  }
};

// StartDda and ToWideRay for eight rays at once, from their ends as floats (one register per axis).
// The same IEEE operations in the same order as the scalar ones, so each lane holds what they would
// give; nothing is fused (core is built with -ffp-contract=off, and the intrinsics are explicit).
// `single` has a lane's bit when both ends lie in one voxel (StartDda's false).
struct WideStart {
  __mmask8 single;
  __m256i key[3], end[3];  // OctoMap keys, as int
  __m512i index, end_index, index_step[3];
  __m512d t_max[3], t_delta[3], length;
};

// CoordToKey for eight coordinates.
VANTAGE_AVX512_TARGET inline __m256i CoordToKeyWide(__m512d resolution_factor, __m256 coordinate) {
  const __m512d scaled = _mm512_mul_pd(resolution_factor, _mm512_cvtps_pd(coordinate));
  const __m512d floored = _mm512_roundscale_pd(scaled, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
  return _mm256_add_epi32(_mm512_cvttpd_epi32(floored), _mm256_set1_epi32(kTreeMaxVal));
}

VANTAGE_AVX512_TARGET inline void StartDdaWide(const __m256 from[3], const __m256 to[3],
                                               double resolution, double resolution_factor,
                                               const std::int64_t stride[3], std::int64_t offset,
                                               WideStart* out) {
  const __m512d factor = _mm512_set1_pd(resolution_factor);
  const __m512d cell = _mm512_set1_pd(resolution);
  const __m256i max_val = _mm256_set1_epi32(kTreeMaxVal);
  __mmask8 same = 0xFF;
  __m256 direction[3];
  for (int i = 0; i < 3; ++i) {
    out->key[i] = CoordToKeyWide(factor, from[i]);
    out->end[i] = CoordToKeyWide(factor, to[i]);
    same = __mmask8(same & _mm256_cmpeq_epi32_mask(out->key[i], out->end[i]));
    direction[i] = _mm256_sub_ps(to[i], from[i]);
  }
  out->single = same;
  // Vector3::norm: the float squares summed in float, the root in double, then back to float.
  const __m256 norm_sq = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(direction[0], direction[0]),
                                                     _mm256_mul_ps(direction[1], direction[1])),
                                       _mm256_mul_ps(direction[2], direction[2]));
  const __m256 length = _mm512_cvtpd_ps(_mm512_sqrt_pd(_mm512_cvtps_pd(norm_sq)));
  out->length = _mm512_cvtps_pd(length);
  out->index = _mm512_set1_epi64(offset);
  out->end_index = out->index;
  const __m512d max_double = _mm512_set1_pd(std::numeric_limits<double>::max());
  for (int i = 0; i < 3; ++i) {
    const __m512d unit = _mm512_cvtps_pd(_mm256_div_ps(direction[i], length));
    const __mmask8 positive = _mm512_cmp_pd_mask(unit, _mm512_setzero_pd(), _CMP_GT_OQ);
    const __mmask8 negative = _mm512_cmp_pd_mask(unit, _mm512_setzero_pd(), _CMP_LT_OQ);
    const __mmask8 moves = __mmask8(positive | negative);
    const __m256i step = _mm256_mask_mov_epi32(
        _mm256_maskz_mov_epi32(positive, _mm256_set1_epi32(1)), negative, _mm256_set1_epi32(-1));
    const __m512d step_d = _mm512_cvtepi32_pd(step);
    // KeyToCoord, then the half cell rounded to float as computeRayKeys does.
    __m512d border =
        _mm512_mul_pd(_mm512_add_pd(_mm512_cvtepi32_pd(_mm256_sub_epi32(out->key[i], max_val)),
                                    _mm512_set1_pd(0.5)),
                      cell);
    const __m512d half = _mm512_mul_pd(_mm512_mul_pd(step_d, cell), _mm512_set1_pd(0.5));
    border = _mm512_add_pd(border, _mm512_cvtps_pd(_mm512_cvtpd_ps(half)));
    const __m512d t_max = _mm512_div_pd(_mm512_sub_pd(border, _mm512_cvtps_pd(from[i])), unit);
    const __m512d t_delta = _mm512_div_pd(cell, _mm512_abs_pd(unit));
    out->t_max[i] = _mm512_mask_mov_pd(max_double, moves, t_max);
    out->t_delta[i] = _mm512_mask_mov_pd(max_double, moves, t_delta);
    const __m512i stride_i = _mm512_set1_epi64(stride[i]);
    out->index = _mm512_add_epi64(out->index,
                                  _mm512_mullo_epi64(_mm512_cvtepi32_epi64(out->key[i]), stride_i));
    out->end_index = _mm512_add_epi64(
        out->end_index, _mm512_mullo_epi64(_mm512_cvtepi32_epi64(out->end[i]), stride_i));
    out->index_step[i] = _mm512_mullo_epi64(_mm512_cvtepi32_epi64(step), stride_i);
  }
}

template <typename Client>
VANTAGE_AVX512_TARGET inline void NextInLane(WideLanes& lanes, int lane, Client& client) {
  WideRay ray;
  lanes.Load(lane, client.Next(lane, &ray) ? &ray : nullptr);
}

// Walks every ray `client` hands out, eight at a time, recording each key after a ray's first that
// it enters at or past its record_from as its cell index (one 8-byte word) at the ray's `out`,
// advancing it. The client provides
//   bool Next(int lane, WideRay* ray)        the lane's next ray; false when none is left
//   void Done(int lane, std::uint64_t* out)  the lane's ray ended, its records ending at `out`
template <typename Client>
__attribute__((target("avx512f,avx512dq,avx512vl"))) void WalkRaysWide(Client& client) {
  WideLanes lanes;
  lanes.Clear();
  const __m512i record_step = _mm512_set1_epi64(8);
  alignas(64) std::uint64_t out_lanes[8];
  for (int lane = 0; lane < 8; ++lane) NextInLane(lanes, lane, client);
  while (lanes.active != 0) {
    const __mmask8 recorded = lanes.RecordsNext();
    const __mmask8 ended = lanes.Step(lanes.active);
    const __mmask8 walking = __mmask8(lanes.active & ~ended & recorded);
    _mm512_mask_i64scatter_epi64(nullptr, walking, lanes.out, lanes.index, 1);
    lanes.out = _mm512_mask_add_epi64(lanes.out, walking, lanes.out, record_step);
    unsigned events = ended;
    if (events != 0) {
      _mm512_store_si512(out_lanes, lanes.out);
      while (events != 0) {
        const int lane = __builtin_ctz(events);
        events &= events - 1;
        client.Done(lane, reinterpret_cast<std::uint64_t*>(out_lanes[lane]));
        NextInLane(lanes, lane, client);
      }
    }
  }
}

}  // namespace vantage::internal
