// The benchmark's figures: the oracle-visible surface of an object every side of which some view
// sees, coverage against it, the area under the curve and the views to a level, and the tables.
#include "compare.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "vantage/sim/objects.h"

namespace vantage::sim_client {
namespace {

using ::testing::HasSubstr;

TEST(Compare, TheAreaUnderTheCurveAndTheViewsToALevelHaveKnownAnswers) {
  // (c1 + c2 + c3 / 2) / 3.
  EXPECT_DOUBLE_EQ(AreaUnderCurve({0.5, 0.8, 1.0}, 3), (0.5 + 0.8 + 0.5) / 3);
  // A curve shorter than n carries its last value on.
  EXPECT_DOUBLE_EQ(AreaUnderCurve({0.5}, 2), (0.5 + 0.25) / 2);
  EXPECT_EQ(ViewsTo({0.5, 0.94, 0.95, 0.99}, 0.95), 3);
  EXPECT_EQ(ViewsTo({0.5, 0.94}, 0.95), 0);
}

TEST(Compare, EverySideOfASphereIsVisibleAndCoverageOfItIsAtLeastTheAbsolute) {
  CompareConfig config;
  config.objects = {"sphere"};
  config.pairs = {{"view_sphere", "vuv"}};
  config.seeds = {1, 2};
  config.base.size = 0.3;
  config.base.resolution = 0.02;
  config.base.width = 48;
  config.base.height = 36;
  config.base.max_views = 4;
  config.base.synthesis_params = {{"count", "24"}};
  config.base.coverage_samples = 3000;
  config.base.random_start = true;
  config.oracle = OracleConfig{{1.0}, 60};
  config.auc_views = 4;
  config.out_dir =
      (std::filesystem::temp_directory_path() / ("vantage_compare_" + std::to_string(::getpid())))
          .string();
  std::ostringstream log;
  const ComparisonResult result = RunComparison(config, log).value();
  ASSERT_EQ(result.rows.size(), 2u);  // vuv and the random baseline
  ASSERT_EQ(result.runs.size(), 4u);
  for (const RunCurves& run : result.runs) {
    // A full sphere of views sees all of a sphere.
    EXPECT_GT(run.visible_share, 0.99) << run.metric << " " << run.seed;
    ASSERT_EQ(run.visible_coverage.size(), 4u);
    for (std::size_t view = 0; view < 4; ++view) {
      EXPECT_GE(run.visible_coverage[view], run.coverage[view] - 1e-12);
      EXPECT_LE(run.visible_coverage[view], 1.0);
    }
  }
  // Random first views: the seeds start from different sides.
  EXPECT_NE(result.runs[0].coverage.front(), result.runs[1].coverage.front());
  const MethodSummary& vuv = result.rows[0];
  EXPECT_TRUE(vuv.has_oracle);
  EXPECT_EQ(vuv.runs, 2);
  EXPECT_GT(vuv.final_visible, 0.8);  // four views of 48x36 rays
  EXPECT_NEAR(vuv.visible_auc,
              (AreaUnderCurve(result.runs[0].visible_coverage, 4) +
               AreaUnderCurve(result.runs[1].visible_coverage, 4)) /
                  2,
              1e-12);
  EXPECT_THAT(MarkdownTable(result.rows, 4), HasSubstr("| sphere | view_sphere | vuv |"));
  const std::string methods = MethodsTable(result.runs, 4);
  EXPECT_THAT(methods, HasSubstr("| view_sphere | vuv |"));
  EXPECT_THAT(methods, HasSubstr("Hardest objects"));
  EXPECT_TRUE(std::filesystem::exists(config.out_dir + "/comparison_curves.csv"));
  std::filesystem::remove_all(config.out_dir);
}

TEST(Compare, EachPairTakesTheParametersItsStrategiesDeclare) {
  CompareConfig config;
  config.objects = {"sphere"};
  config.pairs = {{"view_sphere", "vuv"}, {"frontier_clusters", "vuv"}};
  config.base.size = 0.3;
  config.base.resolution = 0.02;
  config.base.width = 32;
  config.base.height = 24;
  config.base.max_views = 2;
  config.base.coverage_samples = 500;
  config.out_dir = (std::filesystem::temp_directory_path() /
                    ("vantage_compare_params_" + std::to_string(::getpid())))
                       .string();
  std::ostringstream log;
  // sphere_count is frontier_clusters' alone; view_sphere runs without it.
  config.params = "sphere_count=8,synthesis.count=16";
  EXPECT_TRUE(RunComparison(config, log).ok()) << log.str();
  config.params = "no_such_key=1";
  const Status unknown = RunComparison(config, log).status();
  EXPECT_EQ(unknown.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(unknown.message(), HasSubstr("no_such_key"));
  std::filesystem::remove_all(config.out_dir);
}

TEST(Compare, TheOracleIsTheFreeFlyers) {
  SimConfig config;
  config.robot.kind = RobotKind::kTurntable;
  const sim::Mesh mesh = sim::LoadObject("sphere", 0.3).value();
  const Status status = OracleVisibleVoxels(config, mesh, OracleConfig{}).status();
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("--reachable"));
}

}  // namespace
}  // namespace vantage::sim_client
