#include "vantage/reconstructor.h"

#include <gtest/gtest.h>

#include "scenes.h"

namespace vantage {
namespace {

// A simulated free flyer around an exact sphere: sensing is analytic ray casting, the backend a
// session in this process.
class ReconstructorTest : public ::testing::Test {
 protected:
  ReconstructorTest() : pool_(2), planner_(pool_) {
    config_.model.resolution = 0.02;
    config_.model.workspace = Box{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3)};
    config_.sensor = SensorConfig{32, 24, 58, 45, 0.1, 3.0};
    // The 1 m sphere the scene was made for. Its scans send no misses, so a ray without a return
    // leaves its voxels unknown and a view already taken keeps a gain: on the fitted sphere
    // (0.46 m here) two of the plans take the view the sensor is at again.
    request_.synthesis_params = {{"count", "16"}, {"radius", "1.0"}};
    const Pose pose = LookAt(Vec3(1, 0, 0.2), Vec3::Zero());
    initial_ = View{pose, *FreeFlyer().StateForSensorPose(pose)};
  }

  StatusOr<ReconstructionResult> Run(const StopCriteria& criteria,
                                     Reconstructor::PositionFn position = {},
                                     int views_per_plan = 1) {
    session_.emplace(PlanningSession::Create(config_).value());
    LocalBackend backend(*session_, planner_);
    if (!position)
      position = [this](const View& view, const Path*) {
        visited_.push_back(view.sensor_pose.translation());
        return Status::Ok();
      };
    const Sensor& sensor = session_->sensor();
    Reconstructor reconstructor(
        backend, position, [this, &sensor](const View& view) -> StatusOr<Scan> {
          const test::WorldScan world =
              test::ScanSphere(sensor, view.sensor_pose, Vec3::Zero(), 0.15, clear_misses_);
          Scan scan;
          scan.sensor_pose = view.sensor_pose;
          scan.frame = ScanFrame::kWorld;
          scan.points = world.points;
          return scan;
        });
    reconstructor.set_views_per_plan(views_per_plan);
    return reconstructor.Run(initial_, request_, criteria, [this](const ReconstructionStep& step) {
      steps_.push_back(step);
      models_.push_back(session_->model().Stats());
      return Status::Ok();
    });
  }

  SessionConfig config_;
  std::optional<PlanningSession> session_;
  ThreadPool pool_;
  Planner planner_;
  PlanRequest request_;
  View initial_;
  bool clear_misses_ = false;
  std::vector<Vec3> visited_;
  std::vector<ReconstructionStep> steps_;
  std::vector<ModelStats> models_;  // after each step
};

TEST_F(ReconstructorTest, StopsAtTheBudgetWithGrowingKnowledge) {
  StopCriteria criteria;
  criteria.max_scans = 4;
  const ReconstructionResult result = Run(criteria).value();
  EXPECT_EQ(result.stop.reason, StopReason::kMaxScans);
  ASSERT_EQ(result.steps.size(), 4u);
  ASSERT_EQ(steps_.size(), 4u);
  ASSERT_EQ(visited_.size(), 4u);
  EXPECT_TRUE(visited_[0].isApprox(Vec3(1, 0, 0.2)));
  for (std::size_t i = 1; i < result.steps.size(); ++i) {
    EXPECT_GT(models_[i].occupied, models_[i - 1].occupied);
    EXPECT_LT(models_[i].unknown, models_[i - 1].unknown);
    EXPECT_GT(result.steps[i].expected_score, 0);
    EXPECT_GT(result.steps[i].points, 0u);
    EXPECT_EQ(result.steps[i].integration.points, result.steps[i].points);
    // Every view is a new one.
    EXPECT_GT((visited_[i] - visited_[i - 1]).norm(), 0.1);
  }
  EXPECT_EQ(result.steps[0].expected_score, 0);
  EXPECT_GT(result.steps[0].plan_ms, 0);
  EXPECT_EQ(result.steps.back().plan_ms, 0);  // no plan after the last view
  EXPECT_EQ(models_.back().scans, 4u);
}

TEST_F(ReconstructorTest, TakesAWholeSetOfViewsBeforePlanningAgain) {
  request_.top_k = 3;
  request_.selection = Selection::kGreedySet;
  StopCriteria criteria;
  criteria.max_scans = 7;
  const ReconstructionResult result = Run(criteria, {}, /*views_per_plan=*/3).value();
  ASSERT_EQ(result.steps.size(), 7u);
  // A plan after the first view, then one once its set is taken: at most 3 views a plan (fewer
  // when a set holds the view the sensor is at, which is not taken again).
  std::vector<std::size_t> planned_at;
  for (std::size_t i = 0; i + 1 < result.steps.size(); ++i) {
    if (result.steps[i].plan_ms > 0) planned_at.push_back(i);
  }
  ASSERT_GE(planned_at.size(), 2u);
  EXPECT_LE(planned_at.size(), 4u);
  EXPECT_EQ(planned_at[0], 0u);
  for (std::size_t i = 1; i < planned_at.size(); ++i) {
    EXPECT_LE(planned_at[i] - planned_at[i - 1], 3u);
    EXPECT_GE(planned_at[i] - planned_at[i - 1], 2u);
  }
  for (std::size_t i = 1; i < visited_.size(); ++i) {
    EXPECT_GT((visited_[i] - visited_[i - 1]).norm(), 0.1) << i;  // each view of a set is new
  }
  EXPECT_EQ(models_.back().scans, 7u);
}

TEST_F(ReconstructorTest, StopsWhenTheExpectedInformationIsTooLow) {
  StopCriteria criteria;
  criteria.max_scans = 12;
  criteria.min_information = 1e12;
  ReconstructionResult result = Run(criteria).value();
  EXPECT_EQ(result.stop.reason, StopReason::kLowInformation);
  EXPECT_EQ(result.steps.size(), 1u);
}

TEST_F(ReconstructorTest, StopsWhenTheInformationFallsBelowAShareOfTheFirst) {
  StopCriteria criteria;
  criteria.max_scans = 30;
  criteria.min_relative_information = 0.5;
  clear_misses_ = true;  // misses clear free space, so seen space stops being unknown
  ReconstructionResult result = Run(criteria).value();
  EXPECT_EQ(result.stop.reason, StopReason::kLowInformation);
  EXPECT_GE(result.steps.size(), 2u);
  EXPECT_LT(result.steps.size(), 30u);
}

TEST_F(ReconstructorTest, StopsWhenNoCandidateIsFeasible) {
  config_.robot.position_limits = Box{Vec3(0.9, -0.1, 0.1), Vec3(1.1, 0.1, 0.3)};
  StopCriteria criteria;
  criteria.max_scans = 12;
  const ReconstructionResult result = Run(criteria).value();
  EXPECT_EQ(result.stop.reason, StopReason::kNoFeasibleCandidate);
  EXPECT_EQ(result.steps.size(), 1u);
}

TEST_F(ReconstructorTest, PositioningFailureEndsTheRunWithItsStatus) {
  int moves = 0;
  StopCriteria criteria;
  criteria.max_scans = 12;
  const Status status = Run(criteria, [&](const View&, const Path*) {
                          return ++moves == 2 ? Status::Internal("arm fault") : Status::Ok();
                        }).status();
  EXPECT_EQ(status.code(), StatusCode::kInternal);
  EXPECT_EQ(status.message(), "arm fault");
  EXPECT_EQ(steps_.size(), 1u);
}

TEST_F(ReconstructorTest, ZeroBudgetIsInvalid) {
  StopCriteria criteria;
  criteria.max_scans = 0;
  EXPECT_EQ(Run(criteria).status().code(), StatusCode::kInvalidArgument);
  criteria.max_scans = 3;
  criteria.min_relative_information = -1;
  EXPECT_EQ(Run(criteria).status().code(), StatusCode::kInvalidArgument);
}

// The stop policy on its own: budget first, then no candidate, then information, the first best
// score kept per metric.
TEST(StopTracker, FollowsTheCriteriaInOrderAndKeepsTheFirstBestScorePerMetric) {
  StopTracker tracker;
  PlanResult plan;
  plan.candidates = 5;
  StopCriteria criteria;
  criteria.max_scans = 3;
  criteria.min_relative_information = 0.5;
  EXPECT_EQ(tracker.Suggest(plan, "fig", 1, criteria).reason, StopReason::kNoFeasibleCandidate);
  EXPECT_EQ(tracker.Suggest(plan, "fig", 3, criteria).reason, StopReason::kMaxScans);
  plan.views.resize(1);
  plan.views[0].score = 100;
  EXPECT_EQ(tracker.Suggest(plan, "fig", 1, criteria).reason, StopReason::kNone);
  plan.views[0].score = 60;
  EXPECT_EQ(tracker.Suggest(plan, "fig", 1, criteria).reason, StopReason::kNone);
  plan.views[0].score = 40;
  const StopSuggestion low = tracker.Suggest(plan, "fig", 2, criteria);
  EXPECT_EQ(low.reason, StopReason::kLowInformation);
  EXPECT_EQ(low.detail, "best fig score 40, the first was 100");
  // Another metric has a first score of its own.
  EXPECT_EQ(tracker.Suggest(plan, "vuv", 2, criteria).reason, StopReason::kNone);
  EXPECT_EQ(tracker.first_best_scores().at("fig"), 100);
  EXPECT_EQ(tracker.first_best_scores().at("vuv"), 40);
  criteria.min_information = 50;
  EXPECT_EQ(tracker.Suggest(plan, "vuv", 2, criteria).reason, StopReason::kLowInformation);
}

TEST(StopTracker, StopsWhenNoCandidateExpectsAnyGain) {
  // Without an information threshold: a best score of 0 means no view sees anything new.
  StopTracker tracker;
  PlanResult plan;
  plan.candidates = 5;
  plan.views.resize(1);
  plan.views[0].score = 10;
  EXPECT_EQ(tracker.Suggest(plan, "fig", 1, {}).reason, StopReason::kNone);
  plan.views[0].score = 0;
  const StopSuggestion none = tracker.Suggest(plan, "fig", 2, {});
  EXPECT_EQ(none.reason, StopReason::kLowInformation);
  EXPECT_EQ(none.detail,
            "no candidate expects to see anything new: best fig score 0, the first was 10");
}

}  // namespace
}  // namespace vantage
