// What the benches share: the bunny scenes, their scans, and timing.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <vector>

#include "vantage/session.h"
#include "vantage/sim/range_simulator.h"

namespace vantage::bench {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start);
// The value below which `share` of `values` lie (0 for none).
double Percentile(std::vector<double> values, double share);
// The median wall time (ms) of `runs` calls of `work`.
double MedianMs(int runs, const std::function<void()>& work);

// A session of `resolution` over a cube workspace of `edge` metres about the origin, with a
// width x height sensor (58 x 45 degrees, 0.1 to 3 m) on a free flyer.
SessionConfig MakeConfig(double resolution, double edge, int width, int height);
// The simulated scan from `pose`, its rays without a return as misses.
Scan BunnyScan(const sim::RangeSimulator& simulator, const SessionConfig& config, const Pose& pose);
// The benches' object, 0.4 m: the torus with --quick, else the bunny; none (the error printed)
// when it cannot be loaded.
std::optional<sim::Mesh> BenchMesh(bool quick);
// The first view of the benches: 1 m out on +x, a little above, looking at the origin.
extern const Pose kFirstView;

}  // namespace vantage::bench
