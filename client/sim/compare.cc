#include "compare.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <ostream>
#include <sstream>
#include <tuple>

#include "truth_plan.h"
#include "vantage/registry.h"
#include "vantage/sim/objects.h"

namespace vantage::sim_client {
namespace {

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

int ViewsTo(const std::vector<double>& curve, double level) {
  for (std::size_t i = 0; i < curve.size(); ++i) {
    if (curve[i] >= level) return int(i + 1);
  }
  return 0;
}

double AreaUnderCurve(const std::vector<double>& curve, int n) {
  if (curve.empty() || n < 1) return 0;
  const auto at = [&](int view) {
    return curve[std::min<std::size_t>(view - 1, curve.size() - 1)];
  };
  double sum = 0;
  for (int view = 1; view < n; ++view) sum += at(view);
  return (sum + at(n) / 2) / n;
}

std::string MarkdownTable(const std::vector<MethodSummary>& rows, int max_views) {
  std::ostringstream table;
  const bool oracle = !rows.empty() && rows.front().has_oracle;
  const auto views = [](double mean, int reached, int runs) {
    if (reached == 0) return std::string("-");
    std::string text = Fixed(mean, 1);
    if (reached < runs) text += " (" + std::to_string(reached) + "/" + std::to_string(runs) + ")";
    return text;
  };
  if (oracle) {
    table << "| object | synthesis | metric | visible | coverage@" << max_views << " | of visible@"
          << max_views << " | views to 90 % | views to 95 % | views to 99 % | AUC@10 | ms/plan |\n"
          << "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (const MethodSummary& row : rows) {
      table << "| " << row.object << " | " << row.synthesis << " | " << row.metric << " | "
            << Fixed(100 * row.visible_share, 1) << " % | " << Fixed(100 * row.final_coverage, 1)
            << " % | " << Fixed(100 * row.final_visible, 1) << " % | "
            << views(row.visible_to_90, row.visible_reached_90, row.runs) << " | "
            << views(row.visible_to_95, row.visible_reached_95, row.runs) << " | "
            << views(row.visible_to_99, row.visible_reached_99, row.runs) << " | "
            << Fixed(row.visible_auc, 3) << " | " << Fixed(row.ms_per_plan, 0) << " |\n";
    }
  } else {
    table << "| object | synthesis | metric | coverage@" << max_views
          << " | views to 90 % | views to 95 % | AUC | ms/plan |\n"
          << "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: |\n";
    for (const MethodSummary& row : rows) {
      table << "| " << row.object << " | " << row.synthesis << " | " << row.metric << " | "
            << Fixed(100 * row.final_coverage, 1) << " % | "
            << views(row.views_to_90, row.reached_90, row.runs) << " | "
            << views(row.views_to_95, row.reached_95, row.runs) << " | " << Fixed(row.auc, 3)
            << " | " << Fixed(row.ms_per_plan, 0) << " |\n";
    }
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

std::string MethodsTable(const std::vector<RunCurves>& runs, int max_views) {
  // Per method, per object: the mean over seeds of the views to 95 % (never: max_views + 1).
  using Method = std::pair<std::string, std::string>;
  std::map<Method, std::map<std::string, std::vector<int>>> to95, to99;
  std::vector<Method> order;
  std::vector<std::string> objects;
  for (const RunCurves& run : runs) {
    if (run.visible_coverage.empty()) continue;
    const Method method{run.synthesis, run.metric};
    if (std::find(order.begin(), order.end(), method) == order.end()) order.push_back(method);
    if (std::find(objects.begin(), objects.end(), run.object) == objects.end()) {
      objects.push_back(run.object);
    }
    const int v95 = ViewsTo(run.visible_coverage, 0.95), v99 = ViewsTo(run.visible_coverage, 0.99);
    to95[method][run.object].push_back(v95 > 0 ? v95 : max_views + 1);
    to99[method][run.object].push_back(v99 > 0 ? v99 : max_views + 1);
  }
  if (order.empty()) return "";
  const auto mean = [](const std::vector<int>& values) {
    return std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
  };
  const auto median = [](std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  };
  std::ostringstream table;
  table << "| synthesis | metric | mean views to 95 % | median over objects | worst object | "
           "objects past 5 views to 95 % | objects past 10 views to 99 % |\n"
        << "| --- | --- | ---: | ---: | --- | ---: | ---: |\n";
  std::map<std::string, double> best_per_object;
  for (const Method& method : order) {
    std::vector<double> per_object;
    std::string worst;
    double worst_views = -1;
    int past5 = 0, past10 = 0;
    for (const std::string& object : objects) {
      const auto it = to95[method].find(object);
      if (it == to95[method].end()) continue;
      const double views = mean(it->second);
      per_object.push_back(views);
      if (views > worst_views) worst_views = views, worst = object;
      const auto& seeds95 = it->second;
      const auto& seeds99 = to99[method][object];
      past5 += std::any_of(seeds95.begin(), seeds95.end(), [](int v) { return v > 5; }) ? 1 : 0;
      past10 += std::any_of(seeds99.begin(), seeds99.end(), [](int v) { return v > 10; }) ? 1 : 0;
      auto [best, added] = best_per_object.try_emplace(object, views);
      if (!added) best->second = std::min(best->second, views);
    }
    table << "| " << method.first << " | " << method.second << " | "
          << Fixed(std::accumulate(per_object.begin(), per_object.end(), 0.0) /
                       double(per_object.size()),
                   2)
          << " | " << Fixed(median(per_object), 1) << " | " << worst << " ("
          << Fixed(worst_views, 1) << ") | " << past5 << " of " << per_object.size() << " | "
          << past10 << " of " << per_object.size() << " |\n";
  }
  // The hardest objects: those whose best method needs the most views to 95 %.
  std::vector<std::pair<double, std::string>> hardest;
  for (const auto& [object, views] : best_per_object) hardest.emplace_back(-views, object);
  std::sort(hardest.begin(), hardest.end());
  table << "\nHardest objects (views to 95 % of the visible surface by their best method; "
        << max_views + 1 << " = not within " << max_views << "):";
  for (std::size_t i = 0; i < std::min<std::size_t>(5, hardest.size()); ++i) {
    table << (i ? ", " : " ") << hardest[i].second << " " << Fixed(-hardest[i].first, 1);
  }
  table << "\n";
  return table.str();
}

std::string TruthTable(const std::vector<TruthFigures>& truth, const std::vector<RunCurves>& runs) {
  // Mean over seeds of the views to 95 % of each (object, synthesis, metric).
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<int>> to95;
  for (const RunCurves& run : runs) {
    if (run.visible_coverage.empty()) continue;
    const int views = ViewsTo(run.visible_coverage, 0.95);
    to95[{run.object, run.synthesis, run.metric}].push_back(
        views > 0 ? views : int(run.visible_coverage.size()) + 1);
  }
  const auto mean = [](const std::vector<int>& values) {
    return values.empty()
               ? 0.0
               : std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
  };
  std::ostringstream table;
  table << "| object | synthesis | all the candidates see | fewest views to 95 % (any choice of "
           "the candidates) | the plan with the truth (greedy) | the best metric | its views to "
           "95 % |\n"
        << "| --- | --- | ---: | ---: | ---: | --- | ---: |\n";
  std::map<std::string, std::array<double, 4>> sums;
  std::map<std::string, int> objects;
  for (const TruthFigures& row : truth) {
    std::vector<int> fewest;
    bool beyond = false;
    for (const int views : row.fewest_to_95) {
      fewest.push_back(views > 0 ? views : row.max_views + 1);
      beyond = beyond || views == 0;
    }
    const double greedy = mean(to95[{row.object, row.synthesis, kTruthMetric}]);
    std::string best_metric = "-";
    double best = 0;
    for (const auto& [key, values] : to95) {
      const auto& [object, synthesis, metric] = key;
      if (object != row.object || synthesis != row.synthesis || metric == kTruthMetric ||
          metric == "random_views") {
        continue;
      }
      if (best_metric == "-" || mean(values) < best) best = mean(values), best_metric = metric;
    }
    double cover = 0;
    for (const double c : row.candidates_cover) cover += c / double(row.candidates_cover.size());
    table << "| " << row.object << " | " << row.synthesis << " | " << Fixed(100 * cover, 1)
          << " % | " << (beyond ? ">= " : "") << Fixed(mean(fewest), 1) << " | " << Fixed(greedy, 1)
          << " | " << best_metric << " | " << (best_metric == "-" ? "-" : Fixed(best, 1)) << " |\n";
    std::array<double, 4>& sum = sums[row.synthesis];
    sum[0] += mean(fewest), sum[1] += greedy, sum[2] += best, sum[3] += cover;
    ++objects[row.synthesis];
  }
  for (const auto& [synthesis, sum] : sums) {
    const double n = objects[synthesis];
    table << "| **mean over " << objects[synthesis] << " objects** | " << synthesis << " | "
          << Fixed(100 * sum[3] / n, 1) << " % | " << Fixed(sum[0] / n, 2) << " | "
          << Fixed(sum[1] / n, 2) << " | | " << Fixed(sum[2] / n, 2) << " |\n";
  }
  return table.str();
}

namespace {

MethodSummary Summarise(const std::vector<RunCurves>& runs, const std::vector<SimResult>& results,
                        const CompareConfig& config) {
  const RunCurves& first = runs.front();
  MethodSummary row;
  row.object = first.object, row.synthesis = first.synthesis, row.metric = first.metric;
  const int k = config.base.max_views;
  const double n = double(runs.size());
  double plan_ms = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunCurves& run = runs[i];
    ++row.runs;
    row.final_coverage += run.coverage.back() / n;
    row.auc += std::accumulate(run.coverage.begin(), run.coverage.end(), 0.0) / k / n;
    plan_ms += run.ms_per_plan / n;
    const auto add = [](const std::vector<double>& curve, double level, double* sum, int* count) {
      const int views = ViewsTo(curve, level);
      if (views > 0) *sum += views, ++*count;
    };
    add(run.coverage, 0.90, &row.views_to_90, &row.reached_90);
    add(run.coverage, 0.95, &row.views_to_95, &row.reached_95);
    if (!run.visible_coverage.empty()) {
      row.has_oracle = true;
      row.visible_share += run.visible_share / n;
      row.final_visible += run.visible_coverage.back() / n;
      row.visible_auc += AreaUnderCurve(run.visible_coverage, config.auc_views) / n;
      add(run.visible_coverage, 0.90, &row.visible_to_90, &row.visible_reached_90);
      add(run.visible_coverage, 0.95, &row.visible_to_95, &row.visible_reached_95);
      add(run.visible_coverage, 0.99, &row.visible_to_99, &row.visible_reached_99);
    }
    if (config.base.fly_paths) {
      const FlightFigures& flight = results[i].flight;
      row.flown = true;
      row.travelled_m += flight.travelled_m / n;
      row.straight_m += flight.straight_m / n;
      if (flight.to_95_m >= 0) row.travelled_to_95_m += flight.to_95_m, ++row.reached_95_flown;
      row.collisions += flight.collisions;
      row.straight_collisions += flight.straight_collisions;
      row.moves_without_path += flight.straight_moves;
    }
  }
  const auto divide = [](double* sum, int count) {
    if (count > 0) *sum /= count;
  };
  divide(&row.views_to_90, row.reached_90);
  divide(&row.views_to_95, row.reached_95);
  divide(&row.visible_to_90, row.visible_reached_90);
  divide(&row.visible_to_95, row.visible_reached_95);
  divide(&row.visible_to_99, row.visible_reached_99);
  divide(&row.travelled_to_95_m, row.reached_95_flown);
  row.ms_per_plan = plan_ms;
  return row;
}

RunCurves CurvesOf(const SimResult& result, const std::string& object, const std::string& synthesis,
                   const std::string& metric, std::uint64_t seed, int max_views) {
  RunCurves curves;
  curves.object = object, curves.synthesis = synthesis, curves.metric = metric;
  curves.seed = seed;
  double plan_ms = 0;
  int plans = 0;
  for (const StepRecord& step : result.steps) {
    curves.coverage.push_back(step.coverage);
    if (step.visible_coverage >= 0) curves.visible_coverage.push_back(step.visible_coverage);
    if (step.plan_ms > 0) plan_ms += step.plan_ms, ++plans;
  }
  curves.views_taken = result.steps.size();
  // A run that stopped early keeps its last coverage.
  for (std::vector<double>* curve : {&curves.coverage, &curves.visible_coverage}) {
    while (!curve->empty() && int(curve->size()) < max_views) curve->push_back(curve->back());
  }
  curves.visible_share = result.visible_share;
  curves.ms_per_plan = plans ? plan_ms / plans : 0.0;
  return curves;
}

// The run's line in comparison.csv and its views' lines in comparison_curves.csv.
void WriteRun(const RunCurves& curves, int auc_views, std::ostream& csv, std::ostream& curves_csv) {
  const std::vector<double>& visible = curves.visible_coverage;
  const double k = double(curves.coverage.size());
  csv << curves.object << "," << curves.synthesis << "," << curves.metric << "," << curves.seed
      << "," << curves.coverage.back() << "," << ViewsTo(curves.coverage, 0.90) << ","
      << ViewsTo(curves.coverage, 0.95) << ","
      << std::accumulate(curves.coverage.begin(), curves.coverage.end(), 0.0) / k << ","
      << curves.ms_per_plan << "," << curves.views_taken << "," << curves.visible_share << ","
      << (visible.empty() ? -1 : visible.back()) << "," << ViewsTo(visible, 0.90) << ","
      << ViewsTo(visible, 0.95) << "," << ViewsTo(visible, 0.99) << ","
      << AreaUnderCurve(visible, auc_views) << "\n";
  for (std::size_t view = 0; view < curves.coverage.size(); ++view) {
    curves_csv << curves.object << "," << curves.synthesis << "," << curves.metric << ","
               << curves.seed << "," << view + 1 << "," << curves.coverage[view] << ","
               << (visible.empty() ? -1 : visible[view]) << "\n";
  }
}

void LogCurves(const RunCurves& curves, std::ostream& log) {
  const std::vector<double>& visible = curves.visible_coverage;
  if (!curves.coverage.empty())
    log << "coverage " << Fixed(100 * curves.coverage.back(), 1) << " %";
  if (!visible.empty()) {
    log << (curves.coverage.empty() ? "" : ", ") << "of visible " << Fixed(100 * visible.back(), 1)
        << " % (95 % at view " << ViewsTo(visible, 0.95) << ")";
  }
  log << " after " << curves.views_taken << " views";
}

std::vector<std::pair<std::string, std::string>> Methods(const CompareConfig& config) {
  std::vector<std::pair<std::string, std::string>> methods = config.pairs;
  if (methods.empty()) {
    for (const std::string& synthesis : config.synthesis) {
      for (const std::string& metric : config.metrics) methods.emplace_back(synthesis, metric);
    }
  }
  methods.emplace_back("random", "random_views");
  return methods;
}

// A method's name in the plots: the metric alone on the view sphere.
std::string SeriesName(const std::string& synthesis, const std::string& metric) {
  return synthesis == "view_sphere" ? metric : synthesis + "+" + metric;
}

// Every key of config.params is taken by some pair's synthesis method or metric.
Status CheckParams(const CompareConfig& config) {
  std::stringstream stream(config.params);
  for (std::string pair; std::getline(stream, pair, ',');) {
    if (pair.empty()) continue;
    bool taken = false;
    Status last = Status::Ok();
    for (const auto& [synthesis, metric] : Methods(config)) {
      SimConfig run = config.base;
      run.synthesis = synthesis, run.metric = metric;
      last = RouteParams(pair, &run);
      taken = taken || last.ok();
    }
    if (!taken) return last;
  }
  return Status::Ok();
}

}  // namespace

namespace {

// Where a comparison writes as it goes.
struct Outputs {
  std::ofstream csv, curves_csv;
  std::ostream& log;
};

struct MethodRuns {
  std::vector<RunCurves> runs;
  std::vector<SimResult> results;
};

// One method's runs on one object, a run per seed.
StatusOr<MethodRuns> RunMethod(const CompareConfig& config, const SimConfig& base,
                               const sim::Mesh& mesh, const std::string& synthesis,
                               const std::string& metric, Backend& backend, Outputs& out) {
  MethodRuns method;
  for (const std::uint64_t seed : config.seeds) {
    SimConfig run = base;
    run.synthesis = synthesis;
    run.metric = metric;
    run.seed = seed;
    VANTAGE_RETURN_IF_ERROR(RouteParams(config.params, &run, /*skip_undeclared=*/true));
    StatusOr<SimResult> result = RunReconstruction(run, mesh, backend);
    if (!result.ok()) return result.status();
    backend.Close();
    RunCurves curves = CurvesOf(*result, base.object, synthesis, metric, seed, base.max_views);
    WriteRun(curves, config.auc_views, out.csv, out.curves_csv);
    out.log << base.object << " " << synthesis << " " << metric << " seed " << seed << ": ";
    LogCurves(curves, out.log);
    out.log << ", " << Fixed(result->total_s, 1) << " s\n" << std::flush;
    method.runs.push_back(std::move(curves));
    method.results.push_back(std::move(*result));
  }
  return method;
}

// The plan with the truth from each seed's first view, for a synthesis method whose candidates do
// not depend on the model; its greedy curves as the runs of the metric "truth".
StatusOr<MethodRuns> RunTruth(const CompareConfig& config, const SimConfig& base,
                              const sim::Mesh& mesh, const std::string& synthesis,
                              TruthFigures* figures, Outputs& out) {
  MethodRuns method;
  figures->object = base.object, figures->synthesis = synthesis;
  figures->max_views = std::min(config.truth_views, base.max_views);
  for (const std::uint64_t seed : config.seeds) {
    SimConfig run = base;
    run.synthesis = synthesis;
    run.metric = kTruthMetric;
    run.seed = seed;
    VANTAGE_RETURN_IF_ERROR(RouteParams(config.params, &run, /*skip_undeclared=*/true));
    StatusOr<TruthPlan> plan = PlanWithTheTruth(run, mesh, figures->max_views);
    if (!plan.ok()) return plan.status();
    RunCurves curves;
    curves.object = base.object, curves.synthesis = synthesis, curves.metric = kTruthMetric;
    curves.seed = seed;
    curves.visible_coverage = plan->visible_coverage;
    curves.visible_share = plan->visible_share;
    // Of all the samples: the visible ones it covers.
    for (const double c : curves.visible_coverage)
      curves.coverage.push_back(c * plan->visible_share);
    curves.views_taken = curves.visible_coverage.size();
    figures->fewest_to_95.push_back(plan->fewest_views);
    figures->candidates_cover.push_back(plan->candidates_cover);
    WriteRun(curves, config.auc_views, out.csv, out.curves_csv);
    out.log << base.object << " " << synthesis << " " << kTruthMetric << " seed " << seed << ": ";
    LogCurves(curves, out.log);
    out.log << "; all candidates see " << Fixed(100 * plan->candidates_cover, 1)
            << " %; the fewest views to 95 %: "
            << (plan->fewest_views > 0 ? std::to_string(plan->fewest_views)
                                       : "more than " + std::to_string(figures->max_views))
            << " of " << plan->candidates << " candidates\n"
            << std::flush;
    method.runs.push_back(std::move(curves));
    method.results.emplace_back();
  }
  return method;
}

// A method's row, its mean curve in the object's plot, and its runs.
void AddMethod(MethodRuns method, const CompareConfig& config,
               std::vector<std::pair<std::string, std::vector<double>>>* plot,
               ComparisonResult* comparison) {
  const std::vector<RunCurves>& runs = method.runs;
  MethodSummary row = Summarise(runs, method.results, config);
  std::vector<double> mean_curve(std::size_t(config.base.max_views), 0.0);
  for (const RunCurves& run : runs) {
    const std::vector<double>& curve = config.oracle ? run.visible_coverage : run.coverage;
    for (std::size_t i = 0; i < mean_curve.size(); ++i) {
      mean_curve[i] += curve[i] / double(runs.size());
    }
  }
  plot->emplace_back(SeriesName(row.synthesis, row.metric), mean_curve);
  comparison->rows.push_back(std::move(row));
  for (RunCurves& run : method.runs) comparison->runs.push_back(std::move(run));
}

// Every method's curve averaged over all its runs, objects and seeds alike.
std::vector<std::pair<std::string, std::vector<double>>> MeanCurves(
    const std::vector<RunCurves>& all, bool oracle, int max_views) {
  std::vector<std::pair<std::string, std::vector<double>>> mean;
  std::vector<int> runs;
  for (const RunCurves& run : all) {
    const std::string name = SeriesName(run.synthesis, run.metric);
    auto it =
        std::find_if(mean.begin(), mean.end(), [&](const auto& m) { return m.first == name; });
    if (it == mean.end()) {
      mean.emplace_back(name, std::vector<double>(std::size_t(max_views), 0.0));
      runs.push_back(0);
      it = mean.end() - 1;
    }
    const std::vector<double>& curve = oracle ? run.visible_coverage : run.coverage;
    for (std::size_t i = 0; i < it->second.size(); ++i) it->second[i] += curve[i];
    ++runs[std::size_t(it - mean.begin())];
  }
  for (std::size_t m = 0; m < mean.size(); ++m) {
    for (double& value : mean[m].second) value /= runs[m];
  }
  return mean;
}

// The synthesis methods of the comparison that the plan with the truth takes, in their order.
std::vector<std::string> TruthSynthesisMethods(const CompareConfig& config) {
  std::vector<std::string> names;
  if (config.truth_views <= 0 || !config.oracle) return names;
  for (const auto& [synthesis, metric] : Methods(config)) {
    if (metric == "random_views") continue;
    if (synthesis != "view_sphere" && synthesis != "random") continue;
    if (std::find(names.begin(), names.end(), synthesis) == names.end()) names.push_back(synthesis);
  }
  return names;
}

}  // namespace

StatusOr<ComparisonResult> RunComparison(const CompareConfig& config, std::ostream& log) {
  VANTAGE_RETURN_IF_ERROR(CheckParams(config));
  if (config.truth_views > 0 && !config.oracle) {
    return Status::InvalidArgument(
        "--truth-views needs --oracle-views: the plan with the truth "
        "is measured against the oracle-visible surface");
  }
  std::error_code error;
  std::filesystem::create_directories(config.out_dir, error);
  if (error) return Status::InvalidArgument("cannot create " + config.out_dir);
  Outputs out{std::ofstream(config.out_dir + "/comparison.csv"),
              std::ofstream(config.out_dir + "/comparison_curves.csv"), log};
  out.csv << "object,synthesis,metric,seed,final_coverage,views_to_90,views_to_95,auc,ms_per_plan,"
             "views_taken,visible_share,final_visible,visible_to_90,visible_to_95,visible_to_99,"
             "visible_auc10\n";
  out.curves_csv << "object,synthesis,metric,seed,view,coverage,visible_coverage\n";
  std::unique_ptr<Backend> backend = MakeInProcessBackend();
  const int k = config.base.max_views;
  ComparisonResult comparison;
  for (const std::string& object : config.objects) {
    StatusOr<sim::Mesh> mesh = sim::LoadObject(object, config.base.size);
    if (!mesh.ok()) return mesh.status();
    SimConfig base = config.base;
    base.object = object;
    if (config.oracle) {
      StatusOr<std::vector<Vec3>> voxels = OracleVisibleVoxels(base, *mesh, *config.oracle);
      if (!voxels.ok()) return voxels.status();
      base.oracle_voxels = std::make_shared<const std::vector<Vec3>>(std::move(*voxels));
    }
    std::vector<std::pair<std::string, std::vector<double>>> plot;
    for (const auto& [synthesis, metric] : Methods(config)) {
      StatusOr<MethodRuns> method =
          RunMethod(config, base, *mesh, synthesis, metric, *backend, out);
      if (!method.ok()) return method.status();
      AddMethod(std::move(*method), config, &plot, &comparison);
    }
    for (const std::string& synthesis : TruthSynthesisMethods(config)) {
      TruthFigures figures;
      StatusOr<MethodRuns> method = RunTruth(config, base, *mesh, synthesis, &figures, out);
      if (!method.ok()) return method.status();
      AddMethod(std::move(*method), config, &plot, &comparison);
      comparison.truth.push_back(std::move(figures));
    }
    std::ofstream(config.out_dir + "/comparison_" + object + ".svg")
        << CoverageSvg(object + (config.oracle ? ": coverage of the visible surface against views"
                                               : ": coverage against views"),
                       plot, k);
  }
  if (config.objects.size() > 1) {
    std::ofstream(config.out_dir + "/comparison_all.svg")
        << CoverageSvg(std::to_string(config.objects.size()) + " objects: mean coverage" +
                           (config.oracle ? " of the visible surface" : "") + " against views",
                       MeanCurves(comparison.runs, bool(config.oracle), k), k);
  }
  std::ofstream md(config.out_dir + "/comparison.md");
  md << MarkdownTable(comparison.rows, k);
  if (config.oracle) md << "\n" << MethodsTable(comparison.runs, k);
  if (!comparison.truth.empty()) md << "\n" << TruthTable(comparison.truth, comparison.runs);
  return comparison;
}

}  // namespace vantage::sim_client
