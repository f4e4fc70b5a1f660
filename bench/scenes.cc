#include "scenes.h"

#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

#include "vantage/sim/objects.h"

namespace vantage::bench {

std::optional<sim::Mesh> BenchMesh(bool quick) {
  StatusOr<sim::Mesh> mesh = sim::LoadObject(quick ? "torus" : "bunny", 0.4);
  if (!mesh.ok()) {
    std::fprintf(stderr, "vantage-bench: %s\n", mesh.status().message().c_str());
    return std::nullopt;
  }
  return std::move(*mesh);
}

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double Percentile(std::vector<double> values, double share) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, std::size_t(share * double(values.size())))];
}

double MedianMs(int runs, const std::function<void()>& work) {
  std::vector<double> times;
  for (int i = 0; i < runs; ++i) {
    const Clock::time_point start = Clock::now();
    work();
    times.push_back(MillisecondsSince(start));
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

SessionConfig MakeConfig(double resolution, double edge, int width, int height) {
  SessionConfig config;
  config.model.resolution = resolution;
  const double half = 0.5 * edge;
  config.model.workspace = Box{Vec3::Constant(-half), Vec3::Constant(half)};
  config.sensor = SensorConfig{width, height, 58, 45, 0.1, 3.0};
  config.robot.position_limits = Box{Vec3::Constant(-6), Vec3::Constant(6)};
  return config;
}

Scan BunnyScan(const sim::RangeSimulator& simulator, const SessionConfig& config,
               const Pose& pose) {
  const sim::SimulatedScan simulated = simulator.Scan(Sensor(config.sensor), pose);
  Scan scan;
  scan.sensor_pose = pose;
  scan.points = simulated.points;
  scan.misses = simulated.no_returns;
  return scan;
}

const Pose kFirstView = LookAt(Vec3(1, 0, 0.3).normalized(), Vec3::Zero());

}  // namespace vantage::bench
