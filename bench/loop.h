// The loop users wait for: vantage-sim's reconstruction of the bunny in process (view sphere of 64
// at 1 m, fig, 12 views, misses cleared), per view: the wall time of integration and of planning.
#pragma once

#include <string>
#include <vector>

#include "vantage/sim/mesh.h"

namespace vantage::bench {

struct LoopFigures {
  std::string name;
  double integrate_ms = 0, plan_ms = 0;  // per view (plans: the 11 that have one)
  double final_coverage = 0;
  double loop_ms() const { return integrate_ms + plan_ms; }
};

// The loop as it ran before (misses as far points, no clip), as it runs now, and (unless quick)
// at 640x480 and 5 mm.
std::vector<LoopFigures> MeasureLoops(const sim::Mesh& mesh, bool quick);

}  // namespace vantage::bench
