// The greedy set of views: on a small scene it matches the best pair found by brute force for
// the submodular metrics (fig, vuv), each view's score is its marginal gain, the set sees more of
// the unknown than the independent top k, and the visiting order is short.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <map>
#include <set>

#include "scenes.h"
#include "vantage/planner.h"
#include "vantage/registry.h"

namespace vantage {
namespace {

// Fixed candidates, for plans over exactly these poses.
class FixedPoses final : public SynthesisMethod {
 public:
  explicit FixedPoses(std::vector<Pose> poses) : poses_(std::move(poses)) {}
  StatusOr<std::vector<Pose>> Generate(const SynthesisContext&, const StopCheck&) const override {
    return poses_;
  }

 private:
  std::vector<Pose> poses_;
};

// The sphere (0.15 m at the origin) scanned once from +x, at 2 cm; candidates around it.
class GreedySetTest : public ::testing::Test {
 protected:
  GreedySetTest()
      : model_(test::MakeModel(0.02, Box{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3)})),
        sensor_(SensorConfig{32, 24, 58, 45, 0.1, 3.0}),
        pool_(2),
        planner_(pool_) {
    const Pose first = LookAt(Vec3(1, 0, 0), Vec3::Zero());
    const test::WorldScan scan = test::ScanSphere(sensor_, first, Vec3::Zero(), 0.15);
    EXPECT_TRUE(model_.Integrate(scan.points, scan.origin, 3.0).ok());
    // Eight views on a ring around the sphere, two of them side by side behind it.
    for (int i = 0; i < 7; ++i) {
      const double angle = 2 * M_PI * i / 7.0 + 0.3;
      poses_.push_back(LookAt(Vec3(std::cos(angle), std::sin(angle), 0.2), Vec3::Zero()));
    }
    poses_.push_back(LookAt(Vec3(-1, 0.05, 0.2), Vec3::Zero()));
  }

  // The views a plan over `poses` chooses.
  PlanResult Plan(const std::vector<Pose>& poses, const std::string& metric, int k,
                  Selection selection) const {
    PlanRequest request;
    request.metric = metric;
    request.top_k = k;
    request.selection = selection;
    FixedPoses synthesis(poses);
    std::unique_ptr<Metric> scorer = MakeMetric(metric, {}).value();
    return planner_.Plan(model_, sensor_, robot_, request, synthesis, *scorer).value();
  }
  // A set's value: the sum of its views' marginal gains, each given the ones before it.
  double SetValue(const std::vector<Pose>& poses, const std::string& metric) const {
    const PlanResult plan = Plan(poses, metric, int(poses.size()), Selection::kGreedySet);
    double sum = 0;
    for (const ScoredView& view : plan.views) sum += view.score;
    return sum;
  }

  PartialModel model_;
  Sensor sensor_;
  FreeFlyer robot_;
  ThreadPool pool_;
  Planner planner_;
  std::vector<Pose> poses_;
};

TEST_F(GreedySetTest, MatchesTheBestPairOnASmallSceneForSubmodularMetrics) {
  for (const std::string metric : {"fig", "vuv"}) {
    const PlanResult greedy = Plan(poses_, metric, 2, Selection::kGreedySet);
    ASSERT_EQ(greedy.views.size(), 2u) << metric;
    const double greedy_value = greedy.views[0].score + greedy.views[1].score;
    double best = 0;
    for (std::size_t i = 0; i < poses_.size(); ++i) {
      for (std::size_t j = i + 1; j < poses_.size(); ++j) {
        best = std::max(best, SetValue({poses_[i], poses_[j]}, metric));
      }
    }
    EXPECT_GE(greedy_value, (1 - 1 / M_E) * best) << metric;
    EXPECT_NEAR(greedy_value, best, 1e-9 * best) << metric;
  }
}

TEST_F(GreedySetTest, ScoresAreMarginalGainsAndTheSetSeesMoreThanTheIndependentTopK) {
  const PlanResult independent = Plan(poses_, "fig", 3, Selection::kIndependent);
  const PlanResult greedy = Plan(poses_, "fig", 3, Selection::kGreedySet);
  ASSERT_EQ(greedy.views.size(), 3u);
  // The first view is the best alone in both.
  EXPECT_EQ(greedy.views[0].candidate_index, independent.views[0].candidate_index);
  EXPECT_DOUBLE_EQ(greedy.views[0].score, independent.views[0].score);
  // The views after it gain less than they score alone.
  for (std::size_t i = 1; i < greedy.views.size(); ++i) {
    const ScoredView& view = greedy.views[i];
    const PlanResult alone = Plan({poses_[view.candidate_index]}, "fig", 1, Selection::kGreedySet);
    EXPECT_LT(view.score, alone.views[0].score);
  }
  std::vector<Pose> independent_poses, greedy_poses;
  for (const ScoredView& view : independent.views) {
    independent_poses.push_back(view.view.sensor_pose);
  }
  for (const ScoredView& view : greedy.views) greedy_poses.push_back(view.view.sensor_pose);
  // Here 16496 against 16122: the independent three see much the same side.
  EXPECT_GT(SetValue(greedy_poses, "fig"), SetValue(independent_poses, "fig"));
}

TEST_F(GreedySetTest, TheVisitingOrderStartsNearTheRobotAndIsShort) {
  PlanRequest request;
  request.top_k = 8;
  request.current_state = robot_.StateForSensorPose(LookAt(Vec3(1, 0, 0.2), Vec3::Zero()));
  FixedPoses synthesis(poses_);
  std::unique_ptr<Metric> scorer = MakeMetric("fig", {}).value();
  const PlanResult plan =
      planner_.Plan(model_, sensor_, robot_, request, synthesis, *scorer).value();
  ASSERT_EQ(plan.visiting_order.size(), 8u);
  std::vector<std::uint32_t> sorted = plan.visiting_order;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6, 7}));
  // The ring's views in ring order from the one nearest the robot: about one lap, less than the
  // ranking's order.
  const auto& views = plan.views;
  auto cost_along = [&](const std::vector<std::uint32_t>& order) {
    double total = robot_.MotionCost(*request.current_state, views[order[0]].view.state);
    for (std::size_t i = 1; i < order.size(); ++i) {
      total += robot_.MotionCost(views[order[i - 1]].view.state, views[order[i]].view.state);
    }
    return total;
  };
  EXPECT_NEAR(plan.visiting_cost, cost_along(plan.visiting_order), 1e-9);
  EXPECT_LT(plan.visiting_cost, cost_along({0, 1, 2, 3, 4, 5, 6, 7}));
  const Vec3 first = views[plan.visiting_order[0]].view.sensor_pose.translation();
  EXPECT_GT(first.x(), 0.5);                             // the ring view nearest (1, 0, 0.2)
  EXPECT_LT(plan.visiting_cost, 2 * M_PI * 1.02 * 1.1);  // about a lap of the 1 m ring, or less
}

}  // namespace
TEST_F(GreedySetTest, HoldsOnlyViewsWithAGainAndEndsWhereTheGainRunsOut) {
  // Each ring view twice, and two that look away from the sphere: asked for all of them, the set
  // takes each ring view once, never the copy (it adds nothing after the view itself) nor a view
  // that sees nothing, so no view in its visiting order comes without a gain.
  std::vector<Pose> poses;
  for (const Pose& pose : poses_) poses.push_back(pose), poses.push_back(pose);
  poses.push_back(LookAt(Vec3(1, 0, 0.2), Vec3(3, 0, 0.2)));
  poses.push_back(LookAt(Vec3(0, 1, 0.2), Vec3(0, 3, 0.2)));
  const PlanResult plan = Plan(poses, "fig", int(poses.size()), Selection::kGreedySet);
  ASSERT_EQ(plan.views.size(), poses_.size());
  std::set<std::size_t> ring_views;
  for (const ScoredView& view : plan.views) {
    EXPECT_GT(view.score, 0) << view.candidate_index;
    ASSERT_LT(view.candidate_index, 2 * poses_.size()) << "a view that looks away";
    ring_views.insert(view.candidate_index / 2);
  }
  EXPECT_EQ(ring_views.size(), poses_.size());
  EXPECT_EQ(plan.visiting_order.size(), plan.views.size());
  for (const std::string metric : {"vuv", "proximity_count"}) {
    for (const ScoredView& view :
         Plan(poses, metric, int(poses.size()), Selection::kGreedySet).views) {
      EXPECT_GT(view.score, 0) << metric << " " << view.candidate_index;
    }
  }
}

// What one view covers, as the set cover counts it: fig's unknown voxels weighed by entropy, vuv's
// first unknown voxel of each ray weighing 1.
std::map<std::uint32_t, double> Covered(const WorkspaceGrid& grid, const Sensor& sensor,
                                        const Pose& pose, const std::string& metric) {
  const ReferenceEngine engine(grid, sensor);
  ViewTrace trace;
  engine.Trace(pose, &trace);
  std::map<std::uint32_t, double> covered;
  for (const TracedRay& ray : trace.rays) {
    for (std::uint32_t i = ray.begin; i < ray.end; ++i) {
      const TracedVoxel& voxel = trace.voxels[i];
      if (voxel.voxel_class != VoxelClass::kUnknown) continue;
      covered[voxel.index] = metric == "vuv" ? 1.0 : grid.Entropy(voxel.index);
      if (metric == "vuv") break;
    }
  }
  return covered;
}

TEST_F(GreedySetTest, SetCoverIsTheBestSetFoundByBruteForce) {
  const WorkspaceGrid grid(model_);
  const int n = int(poses_.size());
  for (const std::string metric : {"fig", "vuv"}) {
    std::vector<std::map<std::uint32_t, double>> covered;
    for (const Pose& pose : poses_) covered.push_back(Covered(grid, sensor_, pose, metric));
    const auto value_of = [&](const std::vector<std::size_t>& views) {
      std::map<std::uint32_t, double> all;
      for (std::size_t view : views) all.insert(covered[view].begin(), covered[view].end());
      double value = 0;
      for (const auto& [index, weight] : all) value += weight;
      return value;
    };
    for (const int k : {2, 3}) {
      // Every k of the 8 candidates, valued as the voxels they see together.
      double best = 0;
      for (int mask = 0; mask < (1 << n); ++mask) {
        if (std::popcount(unsigned(mask)) != k) continue;
        std::vector<std::size_t> subset;
        for (int i = 0; i < n; ++i) {
          if (mask & (1 << i)) subset.push_back(std::size_t(i));
        }
        best = std::max(best, value_of(subset));
      }
      const PlanResult cover = Plan(poses_, metric, k, Selection::kSetCover);
      ASSERT_EQ(cover.views.size(), std::size_t(k)) << metric << " k " << k;
      double sum = 0;
      std::vector<std::size_t> chosen;
      for (const ScoredView& view : cover.views) {
        sum += view.score;
        chosen.push_back(view.candidate_index);
        EXPECT_LE(view.score, cover.views.front().score);  // largest marginal gain first
      }
      // The scores are the marginal gains of the best set.
      EXPECT_NEAR(value_of(chosen), best, 1e-9 * best) << metric << " k " << k;
      EXPECT_NEAR(sum, best, 1e-9 * best) << metric << " k " << k;
    }
  }
  // fig's greedy set has the same objective: the cover is at least as good.
  double greedy = 0, cover = 0;
  for (const ScoredView& view : Plan(poses_, "fig", 3, Selection::kGreedySet).views) {
    greedy += view.score;
  }
  for (const ScoredView& view : Plan(poses_, "fig", 3, Selection::kSetCover).views) {
    cover += view.score;
  }
  EXPECT_GE(cover, greedy - 1e-9 * cover);
}

TEST_F(GreedySetTest, SetCoverTakesOnlyTheCoverageMetrics) {
  PlanRequest request;
  request.metric = "sig";
  request.top_k = 3;
  request.selection = Selection::kSetCover;
  FixedPoses synthesis(poses_);
  std::unique_ptr<Metric> scorer = MakeMetric("sig", {}).value();
  const Status status =
      planner_.Plan(model_, sensor_, robot_, request, synthesis, *scorer).status();
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("set_cover"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("'sig'"), std::string::npos) << status.message();
}

}  // namespace vantage
