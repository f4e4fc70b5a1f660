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
};

PlanRequest Ranking(int stride) {
  PlanRequest request;
  request.metric = "vuv";  // the default
  request.synthesis_params = {{"count", "64"}, {"radius", "1.0"}};
  request.top_k = 64;  // every candidate's score
  request.ray_stride = stride;
  return request;
}

}  // namespace

int RunRayStride(bool quick) {
  spdlog::set_level(spdlog::level::warn);
  const std::optional<sim::Mesh> mesh = BenchMesh(quick);
  if (!mesh) return 1;
  const sim::RangeSimulator simulator(*mesh);
  ThreadPool pool;
  const Planner planner(pool);
  const std::vector<int> strides = {2, 4, 8};
  int failures = 0;
  std::printf("\nplans on a thinned ray set (bunny, 64 view-sphere candidates at 1 m, vuv)\n");
  std::printf("%-18s %6s %10s %10s %12s %12s %12s\n", "sensor, voxel", "stride", "plan ms",
              "same best", "top 5 held", "gain kept", "least kept");
  const std::vector<std::pair<double, std::pair<int, int>>> cases =
      quick ? std::vector<std::pair<double, std::pair<int, int>>>{{0.02, {160, 120}}}
            : std::vector<std::pair<double, std::pair<int, int>>>{{0.01, {640, 480}},
                                                                  {0.005, {640, 480}}};
  for (const auto& [resolution, size] : cases) {
    const SessionConfig config = MakeConfig(resolution, 0.6, size.first, size.second);
    PlanningSession session = PlanningSession::Create(config).value();
    IntegrationOptions options;
    options.pool = &pool;
    std::map<int, StrideFigures> figures;
    Pose next = kFirstView;
    for (int step = 0; step < (quick ? 2 : 6); ++step) {
      (void)session.Integrate(BunnyScan(simulator, config, next), options).value();
      const auto plan = [&](int stride, double* ms) {
        const Clock::time_point start = Clock::now();
        StatusOr<PlanResult> result =
            planner.Plan(session.model(), session.sensor(), session.robot(), Ranking(stride));
        *ms = MillisecondsSince(start);
        if (!result.ok()) ++failures;
        return result;
      };
      double full_ms = 0;
      const StatusOr<PlanResult> full = plan(1, &full_ms);
      if (!full.ok() || full->views.empty()) break;
      figures[1].plan_ms.push_back(full_ms);
      std::map<std::uint32_t, double> full_score;
      for (const ScoredView& view : full->views) full_score[view.candidate_index] = view.score;
      const double best = full->views.front().score;
      for (const int stride : strides) {
        double ms = 0;
        const StatusOr<PlanResult> thinned = plan(stride, &ms);
        if (!thinned.ok() || thinned->views.empty()) continue;
        StrideFigures& f = figures[stride];
        f.plan_ms.push_back(ms);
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
    const std::string name = std::to_string(size.first) + "x" + std::to_string(size.second) + ", " +
                             std::to_string(int(resolution * 1000 + 0.5)) + " mm";
    const auto median = [](std::vector<double> values) {
      if (values.empty()) return 0.0;
      std::sort(values.begin(), values.end());
      return values[values.size() / 2];
    };
    std::printf("%-18s %6d %10.1f %10s %12s %12s %12s\n", name.c_str(), 1,
                median(figures[1].plan_ms), "-", "-", "-", "-");
    for (const int stride : strides) {
      const StrideFigures& f = figures[stride];
      if (f.plans == 0) continue;
      std::printf("%-18s %6d %10.1f %7d/%-2d %9.1f/5 %11.1f%% %11.1f%%\n", name.c_str(), stride,
                  median(f.plan_ms), f.same_best, f.plans, double(f.top5_shared) / f.plans,
                  100 * f.gain_kept / f.plans, 100 * f.worst_gain);
    }
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace vantage::bench
