#include "ray_stride.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "scenes.h"
#include "vantage/planner.h"
#include "vantage/sim/objects.h"

namespace vantage::bench {
namespace {

struct StrideFigures {
  int plans = 0;
  int same_best = 0;
  int top5_shared = 0;    // summed over plans
  double gain_kept = 0;   // summed: full score of the thinned best / full best
  double worst_gain = 1;  // the least share kept
  std::vector<double> plan_ms;
  std::string chose;  // what the automatic choice was, as a row's name
};

// One pass on every stride-th ray, or two (coarse_stride > 1): each candidate on every
// coarse_stride-th ray, then the best `shortlist` on every ray.
// Both 0: the planner's automatic choice.
struct Thinning {
  int stride = 1;
  int coarse_stride = 1;
  int shortlist = kDefaultShortlist;
  std::string Name() const {
    if (stride == 0 && coarse_stride == 0) return "automatic";
    if (coarse_stride <= 1) return std::to_string(stride);
    return std::to_string(coarse_stride) + ", best " + std::to_string(shortlist);
  }
};

PlanRequest Ranking(const Thinning& thinning, const std::string& radius) {
  PlanRequest request;
  request.metric = "vuv";  // the default
  request.synthesis_params = {{"count", "64"}, {"radius", radius}};
  request.top_k = 5;  // as many as the comparison reads
  request.ray_stride = thinning.stride;
  request.coarse_stride = thinning.coarse_stride;
  request.shortlist = thinning.shortlist;
  return request;
}

struct StrideCase {
  double resolution;
  int width, height;
  std::string radius;  // of the view sphere ("0": fitted)
  double edge;         // of the workspace: 0.48 m is the demo's, the bunny's 0.4 m and a margin
};

}  // namespace

int RunRayStride(bool quick) {
  spdlog::set_level(spdlog::level::warn);
  const std::optional<sim::Mesh> mesh = BenchMesh(quick);
  if (!mesh) return 1;
  const sim::RangeSimulator simulator(*mesh);
  ThreadPool pool;
  const Planner planner(pool);
  const std::vector<Thinning> thinnings = {{2, 1, 1},  {4, 1, 1},  {8, 1, 1},
                                           {1, 2, 8},  {1, 4, 8},  {1, 4, 16},
                                           {1, 8, 16}, {1, 8, 32}, {0, 0, kDefaultShortlist}};
  int failures = 0;
  std::printf("\nplans on a thinned ray set (bunny, 64 view-sphere candidates, vuv)\n");
  std::printf("%-28s %16s %10s %10s %12s %12s %12s\n", "sensor, voxel, sphere", "stride", "plan ms",
              "same best", "top 5 held", "gain kept", "least kept");
  const std::vector<StrideCase> cases =
      quick ? std::vector<StrideCase>{{0.02, 160, 120, "1.0", 0.6}}
            : std::vector<StrideCase>{{0.01, 160, 120, "0", 0.48},
                                      {0.01, 640, 480, "1.0", 0.6},
                                      {0.005, 640, 480, "1.0", 0.6}};
  for (const StrideCase& one : cases) {
    const SessionConfig config = MakeConfig(one.resolution, one.edge, one.width, one.height);
    PlanningSession session = PlanningSession::Create(config).value();
    IntegrationOptions options;
    options.pool = &pool;
    std::map<std::string, StrideFigures> figures;
    Pose next = kFirstView;
    for (int step = 0; step < (quick ? 2 : 6); ++step) {
      (void)session.Integrate(BunnyScan(simulator, config, next), options).value();
      const auto plan = [&](const Thinning& thinning, double* ms, int top_k = 5) {
        PlanRequest request = Ranking(thinning, one.radius);
        request.top_k = top_k;
        const Clock::time_point start = Clock::now();
        StatusOr<PlanResult> result =
            planner.Plan(session.model(), session.sensor(), session.robot(), request);
        *ms = MillisecondsSince(start);
        if (!result.ok()) ++failures;
        return result;
      };
      double full_ms = 0;
      // Every candidate's score on every ray (not timed: its distinct counts cost more), then the
      // one pass over every ray that returns as many views as the others do.
      const StatusOr<PlanResult> full = plan(Thinning{}, &full_ms, 64);
      if (!full.ok() || full->views.empty()) break;
      (void)plan(Thinning{}, &full_ms);
      figures["1"].plan_ms.push_back(full_ms);
      std::map<std::uint32_t, double> full_score;
      for (const ScoredView& view : full->views) full_score[view.candidate_index] = view.score;
      const double best = full->views.front().score;
      for (const Thinning& thinning : thinnings) {
        double ms = 0;
        const StatusOr<PlanResult> thinned = plan(thinning, &ms);
        if (!thinned.ok() || thinned->views.empty()) continue;
        StrideFigures& f = figures[thinning.Name()];
        f.plan_ms.push_back(ms);
        const Thinning chosen{thinned->ray_stride, thinned->coarse_stride,
                              int(thinned->shortlisted)};
        f.chose = thinning.Name() == "automatic" ? "auto: " + chosen.Name() : thinning.Name();
        ++f.plans;
        const std::uint32_t pick = thinned->views.front().candidate_index;
        f.same_best += pick == full->views.front().candidate_index ? 1 : 0;
        for (std::size_t i = 0; i < 5 && i < thinned->views.size(); ++i) {
          for (std::size_t j = 0; j < 5 && j < full->views.size(); ++j) {
            f.top5_shared += thinned->views[i].candidate_index == full->views[j].candidate_index;
          }
        }
        const double kept = best > 0 ? full_score[pick] / best : 1.0;
        f.gain_kept += kept;
        f.worst_gain = std::min(f.worst_gain, kept);
      }
      next = full->views.front().view.sensor_pose;
    }
    char name[64];
    std::snprintf(name, sizeof(name), "%dx%d, %g mm, %s", one.width, one.height,
                  one.resolution * 1000,
                  one.radius == "0" ? "fitted" : (one.radius + " m").c_str());
    const auto median = [](std::vector<double> values) {
      if (values.empty()) return 0.0;
      std::sort(values.begin(), values.end());
      return values[values.size() / 2];
    };
    std::printf("%-28s %16d %10.1f %10s %12s %12s %12s\n", name, 1, median(figures["1"].plan_ms),
                "-", "-", "-", "-");
    for (const Thinning& thinning : thinnings) {
      const StrideFigures& f = figures[thinning.Name()];
      if (f.plans == 0) continue;
      std::printf("%-28s %16s %10.1f %7d/%-2d %9.1f/5 %11.1f%% %11.1f%%\n", name, f.chose.c_str(),
                  median(f.plan_ms), f.same_best, f.plans, double(f.top5_shared) / f.plans,
                  100 * f.gain_kept / f.plans, 100 * f.worst_gain);
    }
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace vantage::bench
