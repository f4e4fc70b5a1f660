// vantage-bench --scaling: how each cost grows with the work (candidates, rays, resolution,
// workspace size, points, concurrent sessions, memory per session). Each measurement is printed
// as a markdown table and written as an SVG plot.
#pragma once

#include <string>

namespace vantage::bench {

struct ScalingOptions {
  std::string out_dir = "bench-scaling";  // the plots, and scaling.md with every table
  bool quick = false;                     // a few small points of each (the ctest smoke run)
  std::string only;                       // comma-separated series names; empty: all
};

// 0 when every measurement ran.
int RunScaling(const ScalingOptions& options);

// One plan (the demo's: 64 view-sphere candidates, 160x120 rays, 1 cm, fig, after one scan of the
// bunny) in process and through the server over loopback TCP: the median wall times of `runs`.
struct ServerOverhead {
  double in_process_ms = 0;
  double through_server_ms = 0;
};
ServerOverhead MeasureServerOverhead(int runs);

}  // namespace vantage::bench
