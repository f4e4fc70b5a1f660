#include "vantage/reconstructor.h"

#include <gtest/gtest.h>

#include "scenes.h"

namespace vantage {
namespace {

// A simulated free flyer around an exact sphere: sensing is analytic ray casting.
class ReconstructorTest : public ::testing::Test {
 protected:
  ReconstructorTest()
      : model_(test::MakeModel(0.02, Box{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3)})),
        sensor_(SensorConfig{32, 24, 58, 45, 0.1, 3.0}),
        pool_(2),
        planner_(pool_) {
    request_.synthesis_params = {{"count", "16"}};
    const Pose pose = LookAt(Vec3(1, 0, 0.2), Vec3::Zero());
    initial_ = View{pose, *robot_.StateForSensorPose(pose)};
  }

  StatusOr<ReconstructionResult> Run(const StopCriteria& criteria, const Robot& robot,
                                     Reconstructor::PositionFn position = {}) {
    if (!position)
      position = [this](const View& view) {
        visited_.push_back(view.sensor_pose.translation());
        return Status::Ok();
      };
    Reconstructor reconstructor(
        model_, sensor_, robot, planner_, position, [this](const View& view) -> StatusOr<Scan> {
          return test::ScanSphere(sensor_, view.sensor_pose, Vec3::Zero(), 0.15, clear_misses_);
        });
    return reconstructor.Run(initial_, request_, criteria,
                             [this](const ReconstructionStep& step) { steps_.push_back(step); });
  }

  PartialModel model_;
  Sensor sensor_;
  FreeFlyer robot_;
  ThreadPool pool_;
  Planner planner_;
  PlanRequest request_;
  View initial_;
  bool clear_misses_ = false;
  std::vector<Vec3> visited_;
  std::vector<ReconstructionStep> steps_;
};

TEST_F(ReconstructorTest, StopsAtTheIterationBudgetWithGrowingKnowledge) {
  StopCriteria criteria;
  criteria.max_iterations = 4;
  const ReconstructionResult result = Run(criteria, robot_).value();
  EXPECT_EQ(result.stop_reason, StopReason::kIterationBudget);
  ASSERT_EQ(result.steps.size(), 4u);
  ASSERT_EQ(steps_.size(), 4u);
  ASSERT_EQ(visited_.size(), 4u);
  EXPECT_TRUE(visited_[0].isApprox(Vec3(1, 0, 0.2)));
  for (std::size_t i = 1; i < result.steps.size(); ++i) {
    EXPECT_GT(result.steps[i].model.occupied, result.steps[i - 1].model.occupied);
    EXPECT_LT(result.steps[i].model.unknown, result.steps[i - 1].model.unknown);
    EXPECT_GT(result.steps[i].expected_score, 0);
    EXPECT_GT(result.steps[i].points, 0u);
    // Every view is a new one.
    EXPECT_GT((visited_[i] - visited_[i - 1]).norm(), 0.1);
  }
  EXPECT_EQ(result.steps[0].expected_score, 0);
}

TEST_F(ReconstructorTest, StopsWhenTheExpectedInformationIsTooLow) {
  StopCriteria criteria;
  criteria.min_information = 1e12;
  ReconstructionResult result = Run(criteria, robot_).value();
  EXPECT_EQ(result.stop_reason, StopReason::kLowInformation);
  EXPECT_EQ(result.steps.size(), 1u);
}

TEST_F(ReconstructorTest, StopsWhenTheInformationFallsBelowAShareOfTheFirst) {
  StopCriteria criteria;
  criteria.max_iterations = 30;
  criteria.min_relative_information = 0.5;
  clear_misses_ = true;  // misses clear free space, so seen space stops being unknown
  ReconstructionResult result = Run(criteria, robot_).value();
  EXPECT_EQ(result.stop_reason, StopReason::kLowInformation);
  EXPECT_GE(result.steps.size(), 2u);
  EXPECT_LT(result.steps.size(), 30u);
}

TEST_F(ReconstructorTest, StopsWhenNoCandidateIsFeasible) {
  FreeFlyerConfig config;
  config.position_limits = Box{Vec3(0.9, -0.1, 0.1), Vec3(1.1, 0.1, 0.3)};
  const FreeFlyer caged(config);
  const ReconstructionResult result = Run(StopCriteria{}, caged).value();
  EXPECT_EQ(result.stop_reason, StopReason::kNoFeasibleCandidate);
  EXPECT_EQ(result.steps.size(), 1u);
}

TEST_F(ReconstructorTest, PositioningFailureEndsTheRunWithItsStatus) {
  int moves = 0;
  const Status status = Run(StopCriteria{}, robot_, [&](const View&) {
                          return ++moves == 2 ? Status::Internal("arm fault") : Status::Ok();
                        }).status();
  EXPECT_EQ(status.code(), StatusCode::kInternal);
  EXPECT_EQ(status.message(), "arm fault");
  EXPECT_EQ(steps_.size(), 1u);
}

TEST_F(ReconstructorTest, ZeroBudgetIsInvalid) {
  StopCriteria criteria;
  criteria.max_iterations = 0;
  EXPECT_EQ(Run(criteria, robot_).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace vantage
