// The AVX-512 view walk (avx512_view_walk.cc), for the AVX-512 RayWalker (avx512_walk.cc).
#pragma once

#include <memory>

#include "simd/ray_walker.h"

namespace vantage::internal {

// A walker that traces views of `set_up` eight rays at a time; the CPU must have AVX-512 F, DQ, VL.
std::unique_ptr<ViewWalker> MakeAvx512ViewWalker(const ViewWalkSetUp& set_up);

// Frees the trace buffers the view walkers keep between traces.
void ReleaseAvx512ViewBuffers();

}  // namespace vantage::internal
