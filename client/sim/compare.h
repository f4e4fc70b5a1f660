// The method comparison: synthesis methods x metrics x objects x seeds, each a simulated
// reconstruction in this process, summarised as a markdown table, a CSV and plots. With an oracle
// each object's coverage is also measured against the surface that the whole view space sees at
// all, so a loss splits into what no view sees and what the plan missed.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "reconstruction.h"
#include "visible_surface.h"

namespace vantage::sim_client {

// Every registered metric: the published ones first, in the order of the README's table, then the
// others (a new metric file, or one a user registered) in name order.
std::vector<std::string> DefaultComparisonMetrics();

struct CompareConfig {
  std::vector<std::string> objects = {"bunny", "armadillo", "dragon"};
  std::vector<std::string> synthesis = {"view_sphere"};
  // Metrics; "random_views" (a random next view, the baseline) is always added.
  std::vector<std::string> metrics = DefaultComparisonMetrics();
  // (synthesis, metric) pairs to run instead of every synthesis x metric (empty: those).
  std::vector<std::pair<std::string, std::string>> pairs;
  std::vector<std::uint64_t> seeds = {1};
  // k=v,... for the strategies (RouteParams): each pair takes the keys its strategies declare,
  // and a key no pair takes is invalid_argument.
  std::string params;
  SimConfig base;  // everything else (max_views, resolution, sensor, random_start, ...)
  std::string out_dir = "comparison";
  // The free flyer's view space for the coverage of what can be seen at all (empty: none).
  std::optional<OracleConfig> oracle;
  // The area under the coverage curve over this many views (SCONE / PC-NBV's protocol).
  int auc_views = 10;
  // With an oracle: also the plan with the truth (truth_plan.h) for each synthesis method of the
  // pairs whose candidates do not depend on the model, its fewest views to 95 % searched up to
  // this many views (0: not run).
  int truth_views = 0;
};

// The metric name of the plan with the truth's runs.
inline constexpr const char* kTruthMetric = "truth";

// One run's curves (one value per view, a run that stopped early keeping its last).
struct RunCurves {
  std::string object, synthesis, metric;
  std::uint64_t seed = 0;
  std::vector<double> coverage;          // of all the samples
  std::vector<double> visible_coverage;  // of those the oracle sees (empty without one)
  double visible_share = -1;             // the share of the samples the oracle sees
  double ms_per_plan = 0;
  std::size_t views_taken = 0;
};

struct MethodSummary {
  std::string object, synthesis, metric;
  double final_coverage = 0;  // mean over seeds, after max_views
  double views_to_90 = 0;     // mean over the seeds that got there; 0 if none did
  double views_to_95 = 0;
  int reached_90 = 0, reached_95 = 0, runs = 0;
  double auc = 0;  // mean coverage over views 1..max_views (a run that stopped keeps its last)
  double ms_per_plan = 0;
  // With an oracle (means over seeds): the share of the surface it sees, the coverage of that
  // after max_views, the views to 90 / 95 / 99 % of it (over the seeds that got there), and the
  // area under that curve over auc_views views, (c1 + ... + c9 + c10 / 2) / 10.
  bool has_oracle = false;
  double visible_share = 0, final_visible = 0;
  double visible_to_90 = 0, visible_to_95 = 0, visible_to_99 = 0;
  int visible_reached_90 = 0, visible_reached_95 = 0, visible_reached_99 = 0;
  double visible_auc = 0;
  // With base.fly_paths: the way flown and what straight lines between the same views would have
  // been (means over seeds), the way to 95 % (over the seeds that got there), and counts summed
  // over seeds: paths nearer the true surface than the body, straight lines that would have
  // been, moves without a path.
  bool flown = false;
  double travelled_m = 0, straight_m = 0, travelled_to_95_m = 0;
  int reached_95_flown = 0, collisions = 0, straight_collisions = 0, moves_without_path = 0;
};

// The plan with the truth on one object with one synthesis method's candidates.
struct TruthFigures {
  std::string object, synthesis;
  std::vector<int> fewest_to_95;         // per seed; 0: more than max_views
  int max_views = 0;                     // how far the exhaustive search went
  std::vector<double> candidates_cover;  // per seed: what the first view and all candidates see
};

struct ComparisonResult {
  std::vector<MethodSummary> rows;
  std::vector<RunCurves> runs;
  std::vector<TruthFigures> truth;
};

// Runs every combination, writes DIR/comparison.md, comparison.csv, comparison_curves.csv and
// comparison_<object>.svg, and prints a line per run to `log`.
StatusOr<ComparisonResult> RunComparison(const CompareConfig& config, std::ostream& log);

// The per-object table (with the oracle's columns when the rows have them).
std::string MarkdownTable(const std::vector<MethodSummary>& rows, int max_views);

// The methods over all objects, from the runs against an oracle: mean and median (over objects)
// of the views to 95 % of the visible surface (a run that never got there counts as max_views + 1),
// the objects where 95 % took more than 5 views or 99 % more than 10, and the hardest objects.
std::string MethodsTable(const std::vector<RunCurves>& runs, int max_views);

// Per object and synthesis method: the fewest views to 95 % of the visible surface that any choice
// of its candidates needs, the plan with the truth's (greedy) views, and the best metric's on the
// same candidates; then their means over the objects. A seed that never gets there counts as the
// search's (or the budget's) views + 1.
std::string TruthTable(const std::vector<TruthFigures>& truth, const std::vector<RunCurves>& runs);

// (c1 + ... + c(n-1) + cn / 2) / n over the first n views of `curve` (its last value carried on).
double AreaUnderCurve(const std::vector<double>& curve, int n);
// The first view (1-based) at which `curve` reaches `level`; 0 if it never does.
int ViewsTo(const std::vector<double>& curve, double level);

}  // namespace vantage::sim_client
