// The ray walks behind the fast engine and dense scan integration: OctoMap's traversal, step for
// step, either as a portable scalar loop or eight rays at a time with AVX-512. Both visit exactly
// the voxels OctoMap's computeRayKeys lists; only the speed differs.
#pragma once

namespace vantage {

enum class RayWalk {
  kScalar,  // the portable loop: every build, every CPU
  kAvx512,  // eight rays at a time: x86-64 builds on a CPU with AVX-512 F, DQ and VL
};

// "scalar", "avx512".
const char* RayWalkName(RayWalk walk);

// True when this build and this CPU can run `walk`.
bool RayWalkAvailable(RayWalk walk);

// The walk used where none is asked for, chosen once per process: the AVX-512 walk where it is
// available, unless the environment variable VANTAGE_RAY_WALK is "scalar". A walk that is asked for
// but not available falls back to the scalar one.
RayWalk DefaultRayWalk();

}  // namespace vantage
