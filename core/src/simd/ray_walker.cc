#include "simd/ray_walker.h"

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace vantage {
namespace internal {

ViewWalkSetUp::ViewWalkSetUp(const WorkspaceGrid& grid_in, const Sensor& sensor_in)
    : grid(grid_in), sensor(sensor_in) {
  const PartialModel& model = grid.model();
  workspace_min = model.workspace_keys().min;
  workspace_max = model.workspace_keys().max;
  bounds = model.WorkspaceBounds();
  for (int axis = 0; axis < 3; ++axis) stride[axis] = grid.Stride(axis);
  const VoxelKey origin = grid.KeyAt(0);
  index_offset = -(std::int64_t(origin[0]) + origin[1] * stride[1] + origin[2] * stride[2]);
  resolution = model.resolution();
  resolution_factor = 1.0 / model.resolution();
}

#if !VANTAGE_HAS_AVX512_WALK
const RayWalker* Avx512Walker() { return nullptr; }
#endif

namespace {

bool CpuHasAvx512() {
#if defined(__x86_64__) && defined(__GNUC__)
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl");
#else
  return false;
#endif
}

}  // namespace

const RayWalker& WalkerFor(RayWalk walk) {
  if (walk == RayWalk::kAvx512 && RayWalkAvailable(RayWalk::kAvx512)) return *Avx512Walker();
  return ScalarWalker();
}

}  // namespace internal

const char* RayWalkName(RayWalk walk) { return walk == RayWalk::kAvx512 ? "avx512" : "scalar"; }

bool RayWalkAvailable(RayWalk walk) {
  if (walk == RayWalk::kScalar) return true;
  static const bool avx512 = internal::Avx512Walker() != nullptr && internal::CpuHasAvx512();
  return avx512;
}

RayWalk DefaultRayWalk() {
  static const RayWalk walk = [] {
    const char* asked = std::getenv("VANTAGE_RAY_WALK");
    if (asked != nullptr && std::strcmp(asked, "scalar") == 0) return RayWalk::kScalar;
    return RayWalkAvailable(RayWalk::kAvx512) ? RayWalk::kAvx512 : RayWalk::kScalar;
  }();
  return walk;
}

}  // namespace vantage
