// Plans in two passes (PlanRequest::coarse_stride, shortlist): every candidate ranked on a coarse
// ray set, the best traced with every ray.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

#include "scenes.h"
#include "vantage/planner.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;

SensorConfig Camera(int width, int height) { return SensorConfig{width, height, 58, 45, 0.1, 3.0}; }

TEST(CoarseStride, AutomaticKeepsCoarseRaysWithinTwoVoxelsAtTheCandidates) {
  // 160x120 over 58 x 45 deg: neighbouring rays 6.93 mm apart a metre out.
  EXPECT_EQ(PlanCoarseStride(Camera(160, 120), 0, 0.01, 0.70), 4);  // 4 x 4.85 mm <= 2 cm
  EXPECT_EQ(PlanCoarseStride(Camera(160, 120), 0, 0.01, 0.87), 2);  // 4 x 6.03 mm > 2 cm
  EXPECT_EQ(PlanCoarseStride(Camera(160, 120), 0, 0.005, 0.70), 2);
  EXPECT_EQ(PlanCoarseStride(Camera(160, 120), 0, 0.01, 1.5), 1);  // 2 x 10.4 mm > 2 cm
  EXPECT_EQ(PlanCoarseStride(Camera(320, 240), 0, 0.01, 0.5), 4);  // 8 x 1.73 mm would do
  // Too few rays: a stride of 2 would leave 24 x 18.
  EXPECT_EQ(PlanCoarseStride(Camera(48, 36), 0, 0.05, 0.5), 1);
  // Asked for.
  EXPECT_EQ(PlanCoarseStride(Camera(48, 36), 3, 0.05, 0.5), 3);
  EXPECT_EQ(PlanCoarseStride(Camera(160, 120), 1, 0.01, 0.70), 1);
}

// A sphere of radius 0.15 m at the origin, scanned once from +x, at 2 cm; 24 candidates on a 1 m
// sphere, a 96x72 camera: the automatic coarse stride is 2 (rays 11.5 mm apart at 1 m).
class TwoPassPlanTest : public ::testing::Test {
 protected:
  TwoPassPlanTest()
      : model_(test::MakeModel(0.02, Box{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3)})),
        sensor_(Camera(96, 72)),
        pool_(2),
        planner_(pool_) {
    const test::WorldScan scan =
        test::ScanSphere(sensor_, LookAt(Vec3(1, 0, 0), Vec3::Zero()), Vec3::Zero(), 0.15);
    EXPECT_TRUE(model_.Integrate(scan.points, scan.origin, 3.0).ok());
    request_.synthesis_params = {{"count", "24"}, {"radius", "1.0"}};
    request_.metric = "fig";
  }

  PlanResult Plan(const PlanRequest& request, EngineKind engine = EngineKind::kFast) const {
    PlanRequest with = request;
    with.engine = engine;
    return planner_.Plan(model_, sensor_, robot_, with).value();
  }

  // Every candidate's score with every ray, by candidate.
  std::map<std::uint32_t, double> OnePassScores() const {
    PlanRequest request = request_;
    request.coarse_stride = 1;
    request.top_k = 24;
    std::map<std::uint32_t, double> scores;
    for (const ScoredView& view : Plan(request).views) scores[view.candidate_index] = view.score;
    return scores;
  }

  PartialModel model_;
  Sensor sensor_;
  FreeFlyer robot_;
  ThreadPool pool_;
  Planner planner_;
  PlanRequest request_;
};

TEST_F(TwoPassPlanTest, TheViewsReturnedCarryTheirScoresOnEveryRayAndTheBestIsTheOnePassBest) {
  const std::map<std::uint32_t, double> full = OnePassScores();
  ASSERT_EQ(full.size(), 24u);
  PlanRequest one_pass = request_;
  one_pass.coarse_stride = 1;
  const PlanResult single = Plan(one_pass);
  EXPECT_EQ(single.coarse_stride, 1);
  EXPECT_EQ(single.shortlisted, 24u);

  const PlanResult result = Plan(request_);  // automatic
  EXPECT_EQ(result.coarse_stride, 2);
  EXPECT_EQ(result.shortlisted, std::uint32_t(kDefaultShortlist));
  ASSERT_EQ(result.views.size(), 10u);
  EXPECT_EQ(result.views.front().candidate_index, single.views.front().candidate_index);
  EXPECT_LT(result.views.front().view.sensor_pose.translation().x(), 0);  // the unseen side
  for (std::size_t i = 0; i < result.views.size(); ++i) {
    const ScoredView& view = result.views[i];
    EXPECT_EQ(view.score, full.at(view.candidate_index)) << i;
    EXPECT_EQ(view.stats.rays, 96u * 72u) << i;
    if (i > 0) {
      EXPECT_GE(result.views[i - 1].utility, view.utility);
    }
  }
  // The same plan from the reference engine.
  const PlanResult reference = Plan(request_, EngineKind::kReference);
  ASSERT_EQ(reference.views.size(), result.views.size());
  for (std::size_t i = 0; i < result.views.size(); ++i) {
    EXPECT_EQ(reference.views[i].candidate_index, result.views[i].candidate_index) << i;
    EXPECT_EQ(reference.views[i].score, result.views[i].score) << i;
  }
}

TEST_F(TwoPassPlanTest, AShortShortlistTracesFewerVoxelsAndKeepsTheBest) {
  PlanRequest request = request_;
  request.coarse_stride = 1;
  const PlanResult single = Plan(request);
  request.coarse_stride = 2;
  request.shortlist = 4;
  request.top_k = 2;
  const PlanResult result = Plan(request);
  EXPECT_EQ(result.coarse_stride, 2);
  EXPECT_EQ(result.shortlisted, 4u);
  ASSERT_EQ(result.views.size(), 2u);
  EXPECT_EQ(result.views.front().candidate_index, single.views.front().candidate_index);
  // 24 views on a quarter of the rays and 4 on all of them, against 24 on all.
  EXPECT_LT(result.voxel_visits, single.voxel_visits / 2);
  // top_k past the shortlist keeps top_k.
  request.top_k = 6;
  EXPECT_EQ(Plan(request).shortlisted, 6u);
}

TEST_F(TwoPassPlanTest, NoCoarsePassWhereItWouldKeepEveryCandidateOrTheRaysAreThinnedAlready) {
  const std::map<std::uint32_t, double> full = OnePassScores();
  PlanRequest request = request_;
  request.shortlist = 24;
  PlanResult result = Plan(request);
  EXPECT_EQ(result.coarse_stride, 1);
  EXPECT_EQ(result.shortlisted, 24u);
  request.shortlist = kDefaultShortlist;
  request.top_k = 30;  // every candidate returned
  result = Plan(request);
  EXPECT_EQ(result.coarse_stride, 1);
  ASSERT_EQ(result.views.size(), 24u);
  for (const ScoredView& view : result.views) EXPECT_EQ(view.score, full.at(view.candidate_index));
  // A sensor the ray stride thinned gets no automatic coarse pass.
  request = request_;
  request.ray_stride = 3;
  result = Plan(request);
  EXPECT_EQ(result.ray_stride, 3);
  EXPECT_EQ(result.coarse_stride, 1);
  request.coarse_stride = 2;  // unless asked
  EXPECT_EQ(Plan(request).coarse_stride, 2);
}

TEST_F(TwoPassPlanTest, AMotionCostRanksInOnePassUnlessAsked) {
  PlanRequest request = request_;
  request.current_state = Plan(request_).views.front().view.state;
  request.motion_cost_weight = 1;
  EXPECT_EQ(Plan(request).coarse_stride, 1);
  request.coarse_stride = 2;
  const PlanResult asked = Plan(request);
  EXPECT_EQ(asked.coarse_stride, 2);
  // The full pass's utilities, with the motion cost.
  for (const ScoredView& view : asked.views) {
    EXPECT_DOUBLE_EQ(view.utility, view.score - view.motion_cost);
  }
}

TEST_F(TwoPassPlanTest, ASetSelectionRanksInOnePassUnlessAsked) {
  PlanRequest request = request_;
  request.selection = Selection::kGreedySet;
  request.top_k = 3;
  EXPECT_EQ(Plan(request).coarse_stride, 1);
  request.coarse_stride = 2;
  const PlanResult asked = Plan(request);
  EXPECT_EQ(asked.coarse_stride, 2);
  EXPECT_EQ(asked.shortlisted, std::uint32_t(kDefaultShortlist));
  EXPECT_EQ(asked.views.size(), 3u);
}

TEST_F(TwoPassPlanTest, BadCoarseStridesAndShortlistsNameTheField) {
  const auto expect_invalid = [&](const PlanRequest& request, const std::string& text) {
    const Status status = planner_.Plan(model_, sensor_, robot_, request).status();
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument) << text;
    EXPECT_THAT(status.message(), HasSubstr(text));
  };
  PlanRequest request = request_;
  request.coarse_stride = 65;
  expect_invalid(request, "coarse_stride must be in [0, 64]");
  request.coarse_stride = -1;
  expect_invalid(request, "coarse_stride");
  request = request_;
  request.shortlist = 0;
  expect_invalid(request, "shortlist must be in [1, 10000], got 0");
  request.shortlist = 10001;
  expect_invalid(request, "shortlist");
}

}  // namespace
}  // namespace vantage
