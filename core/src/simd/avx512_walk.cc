// The AVX-512 walk: a scan's ray keys marked eight rays at a time, and the RayWalker that also
// traces views that way (avx512_view_walk.cc). Compiled only for x86-64 (see core/CMakeLists.txt);
// run only where the CPU has AVX-512 F, DQ and VL (RayWalkAvailable).
//
// GCC 12 flags the intrinsics' own _mm512_undefined_* operands as maybe-uninitialized wherever they
// are inlined; the operands are don't-cares by definition. (Clang has no -Wmaybe-uninitialized.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#pragma GCC diagnostic ignored "-Wuninitialized"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "simd/avx512_dda.h"
#include "simd/avx512_view_walk.h"
#include "simd/ray_walker.h"

namespace vantage::internal {
namespace {

// AdvanceTo for eight rays at once, the three axes' chains of additions side by side: the same
// additions as the scalar loop, in the same order on each axis, so the same states. (Eight rays a
// step beat SumUpTo's jumps over binades, which pay for a division per binade and ray.)
__attribute__((target("avx512f,avx512dq,avx512vl"))) void AdvanceToWide(DdaRay* rays,
                                                                        const double* tau,
                                                                        int count) {
  alignas(64) double t_max[3][8], t_delta[3][8], limit[8];
  alignas(64) std::int64_t steps[3][8];
  for (int lane = 0; lane < 8; ++lane) {
    const bool used = lane < count;
    limit[lane] = used ? tau[lane] : -std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 3; ++axis) {
      // An axis that does not move has the largest double: never below the limit.
      t_max[axis][lane] = used ? rays[lane].t_max[axis] : 0.0;
      t_delta[axis][lane] = used ? rays[lane].t_delta[axis] : 0.0;
    }
  }
  const __m512d limits = _mm512_load_pd(limit);
  const __m512i one = _mm512_set1_epi64(1);
  __m512d t[3], d[3];
  __m512i n[3];
  __mmask8 below[3];
  for (int axis = 0; axis < 3; ++axis) {
    t[axis] = _mm512_load_pd(t_max[axis]);
    d[axis] = _mm512_load_pd(t_delta[axis]);
    n[axis] = _mm512_setzero_si512();
    below[axis] = _mm512_cmp_pd_mask(t[axis], limits, _CMP_LT_OQ);
  }
  while ((below[0] | below[1] | below[2]) != 0) {
    for (int axis = 0; axis < 3; ++axis) {
      t[axis] = _mm512_mask_add_pd(t[axis], below[axis], t[axis], d[axis]);
      n[axis] = _mm512_mask_add_epi64(n[axis], below[axis], n[axis], one);
      below[axis] = _mm512_mask_cmp_pd_mask(below[axis], t[axis], limits, _CMP_LT_OQ);
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    _mm512_store_pd(t_max[axis], t[axis]);
    _mm512_store_si512(steps[axis], n[axis]);
  }
  for (int lane = 0; lane < count; ++lane) {
    for (int axis = 0; axis < 3; ++axis) {
      rays[lane].t_max[axis] = t_max[axis][lane];
      rays[lane].key[axis] += rays[lane].step[axis] * int(steps[axis][lane]);
    }
  }
}

// The dense integration's client of WalkRaysWide: rays are set up eight at a time (the scalar
// StartDda, then AdvanceToWide), each lane's keys land in its buffer as the map's cell numbers and
// are marked when its ray ends. A ray walks keys outside the map's box too (between where it was
// advanced to and its first recorded key), whose numbers alias or leave the map, but those are
// walked over, not recorded: every key recorded lies in the box (checked as it is marked).
struct KeyMarkingClient {
  const octomap::point3d& origin;
  const MarkedRay* rays;
  double resolution;
  double resolution_factor;
  const KeyMap& map;
  std::uint64_t* buffers;  // eight of buffer_size words, one a lane
  std::size_t buffer_size;
  std::size_t next, count;
  // Rays set up and waiting for a lane: [ready_next, ready_count) of ready.
  DdaRay ready[8] = {};
  double ready_record_from[8] = {};
  bool ready_marks_first[8] = {};
  int ready_next = 0, ready_count = 0;

  // The cell number of key 0 (the map's cell of key k is its index: k . stride + cell_offset).
  std::int64_t cell_offset = 0;
  std::uint64_t cells = 0;  // the map's

  void Mark(std::uint64_t cell) {
    if (cell >= cells) throw std::logic_error("dense integration: a ray's key left its map");
    MarkCell(map, std::size_t(cell), 1);
  }
  // The next eight rays that walk, set up.
  void SetUpBatch() {
    ready_next = ready_count = 0;
    double tau[8];
    while (ready_count < 8 && next < count) {
      const MarkedRay& ray = rays[next++];
      DdaRay& dda = ready[ready_count];
      if (!StartDda(origin, ray.end, resolution, resolution_factor, &dda)) {
        continue;  // one voxel: computeRayKeys lists nothing
      }
      dda.length = std::min(dda.length, ray.stop_after);
      tau[ready_count] = ray.advance_to > 0 ? ray.advance_to : -1.0;
      ready_record_from[ready_count] = ray.record_from;
      // computeRayKeys lists the first key (a ray advanced is past it).
      ready_marks_first[ready_count] = ray.advance_to <= 0 && 0.0 >= ray.record_from;
      ++ready_count;
    }
    AdvanceToWide(ready, tau, ready_count);
  }
  __attribute__((noinline)) bool Next(int lane, WideRay* wide_ray) {
    if (ready_next == ready_count) SetUpBatch();
    if (ready_next == ready_count) return false;
    const int i = ready_next++;
    ToWideRay(ready[i], map.stride, cell_offset, wide_ray);
    wide_ray->record_from = ready_record_from[i];
    if (ready_marks_first[i]) Mark(std::uint64_t(wide_ray->index));
    wide_ray->out = buffers + std::size_t(lane) * buffer_size;
    return true;
  }
  void Done(int lane, std::uint64_t* out) {
    for (const std::uint64_t* key = buffers + std::size_t(lane) * buffer_size; key != out; ++key) {
      Mark(*key);
    }
  }
};

class Avx512 final : public RayWalker {
 public:
  RayWalk kind() const override { return RayWalk::kAvx512; }
  std::unique_ptr<ViewWalker> ForView(const ViewWalkSetUp& set_up) const override {
    return MakeAvx512ViewWalker(set_up);
  }
  void MarkRayKeys(const octomap::point3d& origin, const MarkedRay* rays, std::size_t count,
                   double resolution, const KeyMap& map) const override {
    // A ray steps one axis at a time and never back: it records at most the map box's spans.
    const std::size_t max_ray_keys = std::size_t(map.dims[0] + map.dims[1] + map.dims[2]) + 2;
    const std::unique_ptr<std::uint64_t[]> buffers(new std::uint64_t[8 * max_ray_keys]);
    KeyMarkingClient client{origin,       rays, resolution, 1.0 / resolution, map, buffers.get(),
                            max_ray_keys, 0,    count};
    client.cell_offset =
        -(std::int64_t(map.lo[0]) * map.stride[0] + std::int64_t(map.lo[1]) * map.stride[1] +
          std::int64_t(map.lo[2]) * map.stride[2]);
    client.cells = std::uint64_t(map.dims[0] * map.dims[1] * map.dims[2]);
    WalkRaysWide(client);
  }
  void ReleaseBuffers() const override { ReleaseAvx512ViewBuffers(); }
};

}  // namespace

const RayWalker* Avx512Walker() {
  static const Avx512 walker;
  return &walker;
}

}  // namespace vantage::internal
