// Uses vantage::core as a library: a wall in front of the sensor, a plan, and a metric of its own.
#include <cstdio>
#include <memory>

#include "vantage/planner.h"
#include "vantage/registry.h"

namespace {

// Rays that end on an occupied voxel.
class Hits final : public vantage::Metric {
 public:
  void Add(const vantage::ViewTrace& chunk, const vantage::EvaluationContext&, vantage::VoxelMarks&,
           vantage::ScoreSums& sums) const override {
    for (const vantage::TracedRay& ray : chunk.rays) sums.sum += ray.hit_occupied ? 1 : 0;
  }
};

}  // namespace

int main() {
  using namespace vantage;
  PartialModelConfig config;
  config.resolution = 0.05;
  PartialModel model = PartialModel::Create(config).value();
  // A wall at x = 0.1 seen from x = 1.
  std::vector<Vec3> wall;
  for (double y = -0.2; y <= 0.2; y += 0.02) {
    for (double z = -0.2; z <= 0.2; z += 0.02) wall.emplace_back(0.1, y, z);
  }
  if (!model.Integrate(wall, Vec3(1, 0, 0), 3.0).ok()) return 1;
  if (!RegisterMetric({"outside_hits",
                       "rays that hit",
                       {},
                       [](const ParamValues&) { return std::make_unique<Hits>(); }})
           .ok()) {
    return 2;
  }
  ThreadPool pool(1);
  Planner planner(pool);
  PlanRequest request;
  request.metric = "outside_hits";
  request.synthesis_params = {{"count", "16"}};
  request.top_k = 3;
  const Sensor sensor(SensorConfig{16, 12, 58, 45, 0.1, 3.0});
  const StatusOr<PlanResult> plan = planner.Plan(model, sensor, FreeFlyer(), request);
  if (!plan.ok() || plan->views.empty() || !(plan->views.front().score > 0)) {
    std::fprintf(stderr, "plan failed: %s\n",
                 plan.ok() ? "no view sees the wall" : plan.status().ToString().c_str());
    return 3;
  }
  std::printf("outside project: best view sees the wall with %.0f rays, walk %s\n",
              plan->views.front().score, RayWalkName(DefaultRayWalk()));
  return 0;
}
