// vantage-bench --paths, the arm's part: link checks and joint-space paths (arm_paths.cc).
#pragma once

#include "vantage/sim/range_simulator.h"

namespace vantage::bench {

// 0, or 1 when a path's segment is not clear on re-checking it.
int RunArmPaths(bool quick, const sim::RangeSimulator& simulator);

}  // namespace vantage::bench
