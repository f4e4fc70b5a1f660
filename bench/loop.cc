#include "loop.h"

#include <cstdio>
#include <memory>
#include <tuple>

#include "reconstruction.h"

namespace vantage::bench {
namespace {

LoopFigures MeasureLoop(const sim::Mesh& mesh, sim_client::SimConfig config,
                        const std::string& name) {
  LoopFigures figures;
  figures.name = name;
  std::unique_ptr<sim_client::Backend> backend = sim_client::MakeInProcessBackend();
  const sim_client::SimResult result =
      sim_client::RunReconstruction(config, mesh, *backend).value();
  int plans = 0;
  for (const sim_client::StepRecord& step : result.steps) {
    figures.integrate_ms += step.integrate_ms / double(result.steps.size());
    if (step.plan_wall_ms > 0) figures.plan_ms += step.plan_wall_ms, ++plans;
  }
  if (plans > 0) figures.plan_ms /= plans;
  figures.final_coverage = result.steps.back().coverage;
  return figures;
}

}  // namespace

std::vector<LoopFigures> MeasureLoops(const sim::Mesh& mesh, bool quick) {
  sim_client::SimConfig demo;  // the demo's settings, with fig, as the baseline was measured
  demo.metric = "fig";
  demo.sphere_radius = 1.0;  // the view sphere the baseline had, before it was fitted
  demo.coverage_samples = quick ? 2000 : 20000;
  if (quick) {
    demo.max_views = 3;
    demo.resolution = 0.02;
    demo.width = 48;
    demo.height = 36;
  }
  std::vector<LoopFigures> loops;
  sim_client::SimConfig today = demo;  // as the loop ran before: misses as far points, no clip
  today.misses_as_points = true;
  today.region = IntegrationRegion::kEverywhere;
  const std::string settings = quick ? "quick (48x36, 2 cm, 3 views)" : "demo (160x120, 1 cm)";
  loops.push_back(MeasureLoop(mesh, today, settings + ", as before"));
  loops.push_back(MeasureLoop(mesh, demo, settings));
  sim_client::SimConfig hits_only = demo;  // what clearing along the misses costs the loop
  hits_only.clear_misses = false;
  loops.push_back(MeasureLoop(mesh, hits_only, settings + ", hits only"));
  // What scripts/demo runs today: vantage-sim's defaults (vuv on the fitted view sphere).
  // The demo's settings with the two the baseline pinned back at vantage-sim's defaults.
  sim_client::SimConfig defaults = demo;
  defaults.metric = sim_client::SimConfig{}.metric;
  defaults.sphere_radius = sim_client::SimConfig{}.sphere_radius;
  loops.push_back(MeasureLoop(mesh, defaults, settings + ", its defaults"));
  defaults.clear_misses = false;
  loops.push_back(MeasureLoop(mesh, defaults, settings + ", its defaults, hits only"));
  if (quick) return loops;
  for (const auto& [width, height, resolution] : std::vector<std::tuple<int, int, double>>{
           {640, 480, 0.01}, {160, 120, 0.005}, {640, 480, 0.005}}) {
    sim_client::SimConfig config = demo;
    config.width = width;
    config.height = height;
    config.resolution = resolution;
    char name[64];
    std::snprintf(name, sizeof(name), "%dx%d, %g mm", width, height, resolution * 1000);
    loops.push_back(MeasureLoop(mesh, config, name));
    if (width == 640 && resolution == 0.01) {
      config.clear_misses = false;
      loops.push_back(MeasureLoop(mesh, config, std::string(name) + ", hits only"));
    }
  }
  return loops;
}

}  // namespace vantage::bench
