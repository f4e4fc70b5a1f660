// vantage-bench --paths: what safe motion costs. A session with a navigation map after scans of
// the bunny from views around it: the time to cost every candidate of a plan (the navigation
// snapshot and one Dijkstra pass) against the plan's evaluation, and per path, for each planner,
// the success rate, median and p95 planning time, length against the straight line and against
// the grid-optimal path, and the smallest clearance.
#pragma once

namespace vantage::bench {

// 0 when every path found is free in the map it was planned in.
int RunPaths(bool quick);

}  // namespace vantage::bench
