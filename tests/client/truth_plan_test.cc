// The plan with the truth: the exhaustive search for the fewest views against brute force, and on
// a sphere the greedy plan's curve, its bound and its rows in the comparison.
#include "truth_plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <sstream>

#include "compare.h"
#include "vantage/sim/objects.h"

namespace vantage::sim_client {
namespace {

using ::testing::HasSubstr;

// The fewest views (the first included) by trying every subset of the candidates.
int BruteForceFewest(const SampleSet& first, const std::vector<SampleSet>& candidates,
                     std::size_t target, int max_views) {
  int fewest = 0;
  for (std::uint32_t subset = 0; subset < (1u << candidates.size()); ++subset) {
    const int views = 1 + std::popcount(subset);
    if (views > max_views || (fewest > 0 && views >= fewest)) continue;
    SampleSet covered = first;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (subset & (1u << i)) covered.Add(candidates[i]);
    }
    if (covered.Count() >= target) fewest = views;
  }
  return fewest;
}

TEST(TruthPlan, TheFewestViewsAreWhatTryingEveryChoiceFinds) {
  std::mt19937 engine(7);
  int searched = 0, reached = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t samples = 70 + engine() % 60;  // across a word boundary
    const std::size_t count = 4 + engine() % 9;
    const double density = 0.05 + 0.3 * double(engine() % 100) / 100.0;
    std::bernoulli_distribution in(density);
    SampleSet first(samples);
    std::vector<SampleSet> candidates(count, SampleSet(samples));
    for (std::size_t s = 0; s < samples; ++s) {
      if (in(engine)) first.Insert(s);
      for (SampleSet& candidate : candidates) {
        if (in(engine)) candidate.Insert(s);
      }
    }
    const std::size_t target = samples * (50 + engine() % 50) / 100;
    const int max_views = 2 + int(engine() % 5);
    const int expected = BruteForceFewest(first, candidates, target, max_views);
    EXPECT_EQ(FewestViews(first, candidates, target, max_views), expected)
        << "trial " << trial << ": " << count << " candidates, target " << target;
    ++searched;
    reached += expected > 0;
  }
  // Both answers occur: a choice that reaches the target and none that does.
  EXPECT_GT(reached, 20);
  EXPECT_LT(reached, searched - 20);
}

TEST(TruthPlan, TheFirstViewAloneCountsAsOneView) {
  SampleSet first(10), other(10);
  for (std::size_t s = 0; s < 10; ++s) first.Insert(s);
  EXPECT_EQ(FewestViews(first, {other}, 10, 3), 1);
  EXPECT_EQ(first.CountNew(other), 0u);
  EXPECT_EQ(other.CountNew(first), 10u);
}

SimConfig SphereConfig() {
  SimConfig config;
  config.object = "sphere";
  config.size = 0.3;
  config.resolution = 0.02;
  config.width = 48;
  config.height = 36;
  config.max_views = 6;
  config.synthesis_params = {{"count", "16"}};
  config.coverage_samples = 3000;
  config.random_start = true;
  return config;
}

TEST(TruthPlan, OnASphereTheGreedyPlanRisesToAllAndNoChoiceNeedsMoreViews) {
  SimConfig config = SphereConfig();
  const sim::Mesh mesh = sim::LoadObject("sphere", config.size).value();
  config.oracle_voxels = std::make_shared<const std::vector<Vec3>>(
      OracleVisibleVoxels(config, mesh, OracleConfig{{1.0}, 60}).value());
  const TruthPlan plan = PlanWithTheTruth(config, mesh, 5).value();
  EXPECT_EQ(plan.candidates, 16u);
  EXPECT_GT(plan.visible_share, 0.99);
  ASSERT_EQ(plan.visible_coverage.size(), 6u);
  for (std::size_t view = 1; view < 6; ++view) {
    EXPECT_GE(plan.visible_coverage[view], plan.visible_coverage[view - 1]);
  }
  // A view of a sphere sees less than its half: two views never reach 95 %.
  EXPECT_LT(plan.visible_coverage[0], 0.5);
  EXPECT_GE(plan.fewest_views, 3);
  const int greedy = ViewsTo(plan.visible_coverage, 0.95);
  ASSERT_GT(greedy, 0);
  EXPECT_LE(plan.fewest_views, greedy);
  EXPECT_GE(plan.candidates_cover, plan.visible_coverage.back() - 1e-12);
}

TEST(TruthPlan, TakesOnlyCandidatesThatDoNotDependOnTheModel) {
  SimConfig config = SphereConfig();
  const sim::Mesh mesh = sim::LoadObject("sphere", config.size).value();
  EXPECT_THAT(PlanWithTheTruth(config, mesh, 3).status().message(), HasSubstr("oracle-visible"));
  config.oracle_voxels = std::make_shared<const std::vector<Vec3>>();
  config.synthesis = "frontier_clusters";
  const Status status = PlanWithTheTruth(config, mesh, 3).status();
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("frontier_clusters"));
}

TEST(TruthPlan, TheComparisonRunsItBesideTheMetricsAndTablesTheBound) {
  CompareConfig config;
  config.objects = {"sphere"};
  config.pairs = {{"view_sphere", "vuv"}};
  config.seeds = {1};
  config.base = SphereConfig();
  config.oracle = OracleConfig{{1.0}, 60};
  config.truth_views = 5;
  config.out_dir = (std::filesystem::temp_directory_path() /
                    ("vantage_compare_truth_" + std::to_string(::getpid())))
                       .string();
  std::ostringstream log;
  const ComparisonResult result = RunComparison(config, log).value();
  ASSERT_EQ(result.rows.size(), 3u);  // vuv, the random baseline, the truth
  EXPECT_EQ(result.rows[2].metric, kTruthMetric);
  ASSERT_EQ(result.truth.size(), 1u);
  ASSERT_EQ(result.truth[0].fewest_to_95.size(), 1u);
  EXPECT_GE(result.truth[0].fewest_to_95[0], 3);
  const std::string table = TruthTable(result.truth, result.runs);
  EXPECT_THAT(table, HasSubstr("| sphere | view_sphere |"));
  EXPECT_THAT(table, HasSubstr("| vuv |"));
  EXPECT_THAT(table, HasSubstr("mean over 1 objects"));
  config.oracle.reset();
  EXPECT_THAT(RunComparison(config, log).status().message(), HasSubstr("--oracle-views"));
  std::filesystem::remove_all(config.out_dir);
}

}  // namespace
}  // namespace vantage::sim_client
