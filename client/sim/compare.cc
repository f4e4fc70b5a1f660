#include "compare.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>

#include "vantage/registry.h"
#include "vantage/sim/objects.h"

namespace vantage::sim_client {
namespace {

std::vector<double> Curve(const SimResult& result, int max_views) {
  std::vector<double> curve;
  for (const StepRecord& step : result.steps) curve.push_back(step.coverage);
  while (!curve.empty() && int(curve.size()) < max_views) curve.push_back(curve.back());
  return curve;
}

int ViewsTo(const std::vector<double>& curve, double level) {
  for (std::size_t i = 0; i < curve.size(); ++i) {
    if (curve[i] >= level) return int(i + 1);
  }
  return 0;
}

std::string Fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", digits, value);
  return text;
}

}  // namespace

std::vector<std::string> DefaultComparisonMetrics() {
  std::vector<std::string> metrics = {"fig",
                                      "sig",
                                      "vuv",
                                      "rsv",
                                      "occlusion_aware",
                                      "unobserved_voxel",
                                      "rear_side_entropy",
                                      "proximity_count",
                                      "average_entropy",
                                      "voxel_amount_tradeoff"};
  std::vector<std::string> listed;
  for (const MetricInfo& info : RegisteredMetrics()) listed.push_back(info.name);
  // The published order, for those registered; then whatever else is.
  std::vector<std::string> result;
  for (const std::string& name : metrics) {
    if (std::find(listed.begin(), listed.end(), name) != listed.end()) result.push_back(name);
  }
  for (const std::string& name : listed) {
    if (std::find(metrics.begin(), metrics.end(), name) == metrics.end()) result.push_back(name);
  }
  return result;
}

std::string MarkdownTable(const std::vector<MethodSummary>& rows, int max_views) {
  std::ostringstream table;
  table << "| object | synthesis | metric | coverage@" << max_views
        << " | views to 90 % | views to 95 % | AUC | ms/plan |\n"
        << "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: |\n";
  const auto views = [](double mean, int reached, int runs) {
    if (reached == 0) return std::string("-");
    std::string text = Fixed(mean, 1);
    if (reached < runs) text += " (" + std::to_string(reached) + "/" + std::to_string(runs) + ")";
    return text;
  };
  for (const MethodSummary& row : rows) {
    table << "| " << row.object << " | " << row.synthesis << " | " << row.metric << " | "
          << Fixed(100 * row.final_coverage, 1) << " % | "
          << views(row.views_to_90, row.reached_90, row.runs) << " | "
          << views(row.views_to_95, row.reached_95, row.runs) << " | " << Fixed(row.auc, 3) << " | "
          << Fixed(row.ms_per_plan, 0) << " |\n";
  }
  if (rows.empty() || !rows.front().flown) return table.str();
  // The flights: what the paths came to against straight lines between the same views.
  table << "\n| object | synthesis | metric | flown (m) | straight lines (m) | flown to 95 % (m) | "
           "path collisions | straight lines nearer than the body | moves without a path |\n"
        << "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const MethodSummary& row : rows) {
    table << "| " << row.object << " | " << row.synthesis << " | " << row.metric << " | "
          << Fixed(row.travelled_m, 2) << " | " << Fixed(row.straight_m, 2) << " | "
          << views(row.travelled_to_95_m, row.reached_95_flown, row.runs) << " | " << row.collisions
          << " | " << row.straight_collisions << " | " << row.moves_without_path << " |\n";
  }
  return table.str();
}

StatusOr<std::vector<MethodSummary>> RunComparison(const CompareConfig& config, std::ostream& log) {
  std::error_code error;
  std::filesystem::create_directories(config.out_dir, error);
  if (error) return Status::InvalidArgument("cannot create " + config.out_dir);
  std::ofstream csv(config.out_dir + "/comparison.csv");
  csv << "object,synthesis,metric,seed,final_coverage,views_to_90,views_to_95,auc,ms_per_plan,"
         "views_taken\n";
  std::unique_ptr<Backend> backend = MakeInProcessBackend();
  const int k = config.base.max_views;
  std::vector<MethodSummary> rows;
  for (const std::string& object : config.objects) {
    StatusOr<sim::Mesh> mesh = sim::LoadObject(object, config.base.size);
    if (!mesh.ok()) return mesh.status();
    std::vector<std::pair<std::string, std::vector<double>>> plot;
    std::vector<std::pair<std::string, std::string>> methods;
    for (const std::string& synthesis : config.synthesis) {
      for (const std::string& metric : config.metrics) methods.emplace_back(synthesis, metric);
    }
    methods.emplace_back("random", "random_views");
    for (const auto& [synthesis, metric] : methods) {
      MethodSummary row{object, synthesis, metric};
      std::vector<double> mean_curve(std::size_t(k), 0.0);
      double plan_ms = 0;
      int plans = 0;
      for (const std::uint64_t seed : config.seeds) {
        SimConfig run = config.base;
        run.object = object;
        run.synthesis = synthesis;
        run.metric = metric;
        run.seed = seed;
        StatusOr<SimResult> result = RunReconstruction(run, *mesh, *backend);
        if (!result.ok()) return result.status();
        backend->Close();
        const std::vector<double> curve = Curve(*result, k);
        double auc = 0;
        for (std::size_t i = 0; i < curve.size(); ++i) {
          auc += curve[i] / k;
          mean_curve[i] += curve[i] / double(config.seeds.size());
        }
        for (const StepRecord& step : result->steps) {
          if (step.plan_ms > 0) plan_ms += step.plan_ms, ++plans;
        }
        const int to90 = ViewsTo(curve, 0.90), to95 = ViewsTo(curve, 0.95);
        ++row.runs;
        row.final_coverage += curve.back() / double(config.seeds.size());
        row.auc += auc / double(config.seeds.size());
        if (to90 > 0) row.views_to_90 += to90, ++row.reached_90;
        if (to95 > 0) row.views_to_95 += to95, ++row.reached_95;
        if (run.fly_paths) {
          const FlightFigures& flight = result->flight;
          row.flown = true;
          row.travelled_m += flight.travelled_m / double(config.seeds.size());
          row.straight_m += flight.straight_m / double(config.seeds.size());
          if (flight.to_95_m >= 0) row.travelled_to_95_m += flight.to_95_m, ++row.reached_95_flown;
          row.collisions += flight.collisions;
          row.straight_collisions += flight.straight_collisions;
          row.moves_without_path += flight.straight_moves;
        }
        csv << object << "," << synthesis << "," << metric << "," << seed << "," << curve.back()
            << "," << to90 << "," << to95 << "," << auc << "," << (plans ? plan_ms / plans : 0.0)
            << "," << result->steps.size() << "\n";
        log << object << " " << synthesis << " " << metric << " seed " << seed << ": coverage "
            << Fixed(100 * curve.back(), 1) << " % after " << result->steps.size() << " views, AUC "
            << Fixed(auc, 3) << ", " << Fixed(result->total_s, 1) << " s\n"
            << std::flush;
      }
      if (row.reached_90) row.views_to_90 /= row.reached_90;
      if (row.reached_95) row.views_to_95 /= row.reached_95;
      if (row.reached_95_flown) row.travelled_to_95_m /= row.reached_95_flown;
      row.ms_per_plan = plans ? plan_ms / plans : 0.0;
      rows.push_back(row);
      plot.emplace_back(metric, mean_curve);
    }
    std::ofstream(config.out_dir + "/comparison_" + object + ".svg")
        << CoverageSvg(object + ": coverage against views", plot, k);
  }
  std::ofstream(config.out_dir + "/comparison.md") << MarkdownTable(rows, k);
  return rows;
}

}  // namespace vantage::sim_client
