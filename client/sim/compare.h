// The method comparison: synthesis methods x metrics x objects x seeds, each a simulated
// reconstruction in this process, summarised as a markdown table, a CSV and plots.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "reconstruction.h"

namespace vantage::sim_client {

// Every registered metric: the published ones first, in the order of the README's table, then the
// others (a new metric file, or one a user registered) in name order.
std::vector<std::string> DefaultComparisonMetrics();

struct CompareConfig {
  std::vector<std::string> objects = {"bunny", "armadillo", "dragon"};
  std::vector<std::string> synthesis = {"view_sphere"};
  // Metrics; "random_views" (a random next view, the baseline) is always added.
  std::vector<std::string> metrics = DefaultComparisonMetrics();
  std::vector<std::uint64_t> seeds = {1};
  SimConfig base;  // everything else (max_views, resolution, sensor, ...)
  std::string out_dir = "comparison";
};

struct MethodSummary {
  std::string object, synthesis, metric;
  double final_coverage = 0;  // mean over seeds, after max_views
  double views_to_90 = 0;     // mean over the seeds that got there; 0 if none did
  double views_to_95 = 0;
  int reached_90 = 0, reached_95 = 0, runs = 0;
  double auc = 0;  // mean coverage over views 1..max_views (a run that stopped keeps its last)
  double ms_per_plan = 0;
  // With base.fly_paths: the way flown and what straight lines between the same views would have
  // been (means over seeds), the way to 95 % (over the seeds that got there), and counts summed
  // over seeds: paths nearer the true surface than the body, straight lines that would have
  // been, moves without a path.
  bool flown = false;
  double travelled_m = 0, straight_m = 0, travelled_to_95_m = 0;
  int reached_95_flown = 0, collisions = 0, straight_collisions = 0, moves_without_path = 0;
};

// Runs every combination, writes DIR/comparison.md, .csv and comparison_<object>.svg, and
// prints a line per run to `log`.
StatusOr<std::vector<MethodSummary>> RunComparison(const CompareConfig& config, std::ostream& log);

std::string MarkdownTable(const std::vector<MethodSummary>& rows, int max_views);

}  // namespace vantage::sim_client
