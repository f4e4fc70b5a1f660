#include "vantage/planner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "scenes.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;

// A sphere of radius 0.15 m at the origin, scanned once from +x, at 2 cm.
class PlannerTest : public ::testing::Test {
 protected:
  PlannerTest()
      : model_(test::MakeModel(0.02, Box{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3)})),
        sensor_(SensorConfig{32, 24, 58, 45, 0.1, 3.0}),
        pool_(2),
        planner_(pool_) {
    const test::WorldScan scan = test::ScanSphere(sensor_, first_view_, Vec3::Zero(), 0.15);
    EXPECT_TRUE(model_.Integrate(scan.points, scan.origin, 3.0).ok());
    request_.synthesis_params = {{"count", "24"}, {"radius", "1.0"}};
  }

  PlanResult Plan(const PlanRequest& request) const {
    return planner_.Plan(model_, sensor_, robot_, request).value();
  }

  Pose first_view_ = LookAt(Vec3(1, 0, 0), Vec3::Zero());
  PartialModel model_;
  Sensor sensor_;
  FreeFlyer robot_;
  ThreadPool pool_;
  Planner planner_;
  PlanRequest request_;
};

TEST_F(PlannerTest, RanksByUtilityAndTheBestViewFacesTheUnseenSide) {
  const PlanResult result = Plan(request_);
  EXPECT_EQ(result.candidates, 24u);
  EXPECT_EQ(result.feasible, 24u);
  ASSERT_EQ(result.views.size(), 10u);
  for (std::size_t i = 1; i < result.views.size(); ++i) {
    EXPECT_GE(result.views[i - 1].utility, result.views[i].utility);
  }
  const ScoredView& best = result.views.front();
  EXPECT_GT(best.score, 0);
  const Vec3 position = best.view.sensor_pose.translation();
  EXPECT_GT(best.view.sensor_pose.linear().col(2).dot(-position.normalized()), 0.999);
  EXPECT_LT(position.x(), 0);  // the far side, which the first scan could not see
  EXPECT_GT(best.stats.unknown, 0u);
  EXPECT_EQ(best.stats.rays, 32u * 24u);
  EXPECT_GT(result.voxel_visits, 0u);
  // The robot state reproduces the pose.
  EXPECT_TRUE(robot_.SensorPose(best.view.state).isApprox(best.view.sensor_pose, 1e-9));
}

TEST_F(PlannerTest, ResultsAreIdenticalWhateverTheThreadCount) {
  for (const char* metric : {"fig", "occlusion_aware", "proximity_count"}) {
    PlanRequest request = request_;
    request.metric = metric;
    request.top_k = 24;
    ThreadPool one(1), four(4);
    const PlanResult a = Planner(one).Plan(model_, sensor_, robot_, request).value();
    const PlanResult b = Planner(four).Plan(model_, sensor_, robot_, request).value();
    ASSERT_EQ(a.views.size(), b.views.size());
    for (std::size_t i = 0; i < a.views.size(); ++i) {
      EXPECT_EQ(a.views[i].candidate_index, b.views[i].candidate_index) << metric;
      EXPECT_EQ(a.views[i].score, b.views[i].score) << metric;
    }
  }
}

// Distinct voxel counts come from the scoring pass when every view is returned, from a second
// trace of the returned views otherwise: the same counts either way.
TEST_F(PlannerTest, DistinctCountsAreTheSameWhetherAllOrSomeViewsAreReturned) {
  PlanRequest request = request_;
  request.metric = "fig";
  request.top_k = 10000;  // more than the candidates
  const PlanResult all = Plan(request);
  request.top_k = 5;
  const PlanResult some = Plan(request);
  ASSERT_EQ(some.views.size(), 5u);
  ASSERT_GT(all.views.size(), 5u);
  for (std::size_t i = 0; i < some.views.size(); ++i) {
    const ViewStats& a = all.views[i].stats;
    const ViewStats& b = some.views[i].stats;
    EXPECT_EQ(all.views[i].candidate_index, some.views[i].candidate_index);
    EXPECT_EQ(a.free, b.free);
    EXPECT_EQ(a.unknown, b.unknown);
    EXPECT_EQ(a.occupied, b.occupied);
    EXPECT_EQ(a.voxel_visits, b.voxel_visits);
    EXPECT_EQ(a.rays_hit_occupied, b.rays_hit_occupied);
    EXPECT_GT(a.free + a.unknown + a.occupied, 0u);
    EXPECT_LE(a.free + a.unknown + a.occupied, a.voxel_visits);
    // Against sets of the traced voxels, class by class.
    const WorkspaceGrid grid(model_);
    ViewTrace trace;
    ReferenceEngine(grid, sensor_).Trace(all.views[i].view.sensor_pose, &trace);
    std::set<std::uint32_t> seen[3];
    for (const TracedVoxel& voxel : trace.voxels) {
      seen[std::size_t(voxel.voxel_class)].insert(voxel.index);
    }
    EXPECT_EQ(a.free, seen[0].size());
    EXPECT_EQ(a.unknown, seen[1].size());
    EXPECT_EQ(a.occupied, seen[2].size());
    EXPECT_EQ(a.voxel_visits, trace.voxels.size());
  }
}

TEST_F(PlannerTest, TiesBreakByCandidateOrder) {
  PlanRequest request = request_;
  request.metric = "rsv";
  request.min_overlap = 1.0;  // every view is rejected: all score 0
  request.top_k = 24;
  const PlanResult result = Plan(request);
  ASSERT_EQ(result.views.size(), 24u);
  for (std::size_t i = 0; i < result.views.size(); ++i) {
    EXPECT_EQ(result.views[i].candidate_index, i);
    EXPECT_TRUE(result.views[i].overlap_rejected);
    EXPECT_EQ(result.views[i].score, 0);
  }
}

TEST_F(PlannerTest, MotionCostFavoursNearbyViews) {
  PlanRequest request = request_;
  request.current_state = robot_.StateForSensorPose(first_view_);
  request.motion_cost_weight = 1e6;
  const PlanResult result = Plan(request);
  // The nearest candidate to the current pose wins however little it sees.
  double nearest = 1e9;
  const std::vector<Pose> all =
      MakeSynthesisMethod("view_sphere", request.synthesis_params)
          .value()
          ->Generate({model_, WorkspaceGrid(model_), sensor_, robot_, Vec3::Zero()}, {})
          .value();
  for (const Pose& pose : all) {
    nearest = std::min(nearest,
                       robot_.MotionCost(*request.current_state, *robot_.StateForSensorPose(pose)));
  }
  EXPECT_NEAR(result.views.front().motion_cost, nearest, 1e-12);
  EXPECT_DOUBLE_EQ(result.views.front().utility,
                   result.views.front().score - 1e6 * result.views.front().motion_cost);
}

TEST_F(PlannerTest, InfeasibleViewsAreFilteredOut) {
  FreeFlyerConfig config;
  config.position_limits = Box{Vec3(0, -3, -3), Vec3(3, 3, 3)};  // x >= 0 only
  const FreeFlyer robot(config);
  const PlanResult limited = planner_.Plan(model_, sensor_, robot, request_).value();
  EXPECT_LT(limited.feasible, limited.candidates);
  for (const ScoredView& view : limited.views) {
    EXPECT_GE(view.view.sensor_pose.translation().x(), 0);
  }
  // Views inside the unknown interior of the workspace are not feasible either.
  PlanRequest inside = request_;
  inside.synthesis_params["radius"] = "0.05";
  const PlanResult none = Plan(inside);
  EXPECT_EQ(none.feasible, 0u);
  EXPECT_TRUE(none.views.empty());
}

TEST_F(PlannerTest, EvaluateScoresGivenViewsLikePlanDoes) {
  PlanRequest request = request_;
  request.top_k = 3;
  const PlanResult plan = Plan(request);
  std::vector<Pose> poses;
  for (const ScoredView& view : plan.views) poses.push_back(view.view.sensor_pose);
  poses.push_back(LookAt(Vec3(0.01, 0, 0), Vec3(1, 0, 0)));  // inside the unknown interior
  const Planner::Evaluation evaluation =
      planner_.Evaluate(model_, sensor_, robot_, poses, request.metric, {}, EngineKind::kReference)
          .value();
  ASSERT_EQ(evaluation.views.size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(evaluation.views[i].score, plan.views[i].score);
    EXPECT_TRUE(evaluation.feasible[i]);
  }
  EXPECT_FALSE(evaluation.feasible[3]);
}

TEST_F(PlannerTest, PlanningBeforeAnyScanIsAFailedPrecondition) {
  const PartialModel empty =
      test::MakeModel(0.02, Box{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3)});
  const Status status = planner_.Plan(empty, sensor_, robot_, request_).status();
  EXPECT_EQ(status.code(), StatusCode::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr("scan"));
}

TEST_F(PlannerTest, BadRequestsNameTheField) {
  const auto expect_invalid = [&](const PlanRequest& request, const std::string& text) {
    const Status status = planner_.Plan(model_, sensor_, robot_, request).status();
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument) << text;
    EXPECT_THAT(status.message(), HasSubstr(text));
  };
  PlanRequest request = request_;
  request.top_k = 0;
  expect_invalid(request, "top_k");
  request = request_;
  request.min_overlap = 1.5;
  expect_invalid(request, "min_overlap");
  request = request_;
  request.motion_cost_weight = -1;
  expect_invalid(request, "motion_cost_weight");
  request = request_;
  request.motion_cost_weight = 1;
  expect_invalid(request, "needs current_robot_pose");
  request = request_;
  request.current_state = RobotState{0, 0, 0};
  expect_invalid(request, "current_robot_pose");
  request = request_;
  request.metric = "nope";
  expect_invalid(request, "unknown metric 'nope'");
  request = request_;
  request.synthesis_params["count"] = "-3";
  expect_invalid(request, "'count'");
  request = request_;
  request.ray_stride = 65;
  expect_invalid(request, "ray_stride must be in [0, 64]");
  request.ray_stride = -1;
  expect_invalid(request, "ray_stride");
}

TEST(RayStride, AutomaticThinsOnlyPastTheDefaultSensorsRays) {
  const auto config = [](int width, int height) {
    return SensorConfig{width, height, 58, 45, 0.1, 3.0};
  };
  EXPECT_EQ(PlanRayStride(config(160, 120), 0), 1);
  EXPECT_EQ(PlanRayStride(config(32, 24), 0), 1);
  EXPECT_EQ(PlanRayStride(config(320, 240), 0), 1);
  EXPECT_EQ(PlanRayStride(config(321, 240), 0), 2);    // 161 x 120
  EXPECT_EQ(PlanRayStride(config(640, 480), 0), 2);    // 320 x 240
  EXPECT_EQ(PlanRayStride(config(1280, 720), 0), 4);   // 320 x 180; 3 gives 427 x 240
  EXPECT_EQ(PlanRayStride(config(1920, 1080), 0), 6);  // 320 x 180; 5 gives 384 x 216
  EXPECT_EQ(PlanRayStride(config(640, 480), 1), 1);    // asked for
  EXPECT_EQ(PlanRayStride(config(32, 24), 3), 3);
  const SensorConfig thinned = SubsampledSensor(config(1280, 720), 3);
  EXPECT_EQ(thinned.width, 427);
  EXPECT_EQ(thinned.height, 240);
  EXPECT_EQ(thinned.horizontal_fov_deg, 58);
  EXPECT_EQ(thinned.vertical_fov_deg, 45);
  EXPECT_EQ(thinned.max_depth, 3.0);
}

// A plan with a ray stride is, view for view, the plan of the thinned sensor with every ray, and
// says which stride it traced with.
TEST_F(PlannerTest, AThinnedPlanIsThePlanOfTheThinnedSensor) {
  const Sensor large(SensorConfig{96, 72, 58, 45, 0.1, 3.0});
  const Sensor thinned(SubsampledSensor(large.config(), 3));  // 32 x 24
  PlanRequest request = request_;
  request.ray_stride = 3;
  const PlanResult strided = planner_.Plan(model_, large, robot_, request).value();
  request.ray_stride = 1;
  const PlanResult direct = planner_.Plan(model_, thinned, robot_, request).value();
  EXPECT_EQ(strided.ray_stride, 3);
  EXPECT_EQ(strided.rays_per_view, 32u * 24u);
  EXPECT_EQ(direct.ray_stride, 1);
  ASSERT_EQ(strided.views.size(), direct.views.size());
  for (std::size_t i = 0; i < strided.views.size(); ++i) {
    EXPECT_EQ(strided.views[i].candidate_index, direct.views[i].candidate_index) << i;
    EXPECT_EQ(strided.views[i].score, direct.views[i].score) << i;
    EXPECT_EQ(strided.views[i].stats.rays, 32u * 24u);
  }
  EXPECT_LT(strided.views.front().view.sensor_pose.translation().x(), 0);  // the far side
  // Every ray of the large sensor: 9x the rays.
  const PlanResult every_ray = planner_.Plan(model_, large, robot_, request).value();
  EXPECT_EQ(every_ray.rays_per_view, 96u * 72u);
  EXPECT_EQ(every_ray.views.front().stats.rays, 96u * 72u);
  // The default (0) thins nothing this small.
  request.ray_stride = 0;
  EXPECT_EQ(planner_.Plan(model_, large, robot_, request).value().ray_stride, 1);
}

// A budget that grants what it is asked while it has room, and keeps account.
class CountedMemory final : public PlanMemory {
 public:
  explicit CountedMemory(std::uint64_t budget) : budget_(budget) {}
  Status Reserve(std::uint64_t bytes, const std::string& what) override {
    if (reserved_ + bytes > budget_) return Status::ResourceExhausted(what + ": no room");
    reserved_ += bytes;
    asked.emplace_back(what, bytes);
    return Status::Ok();
  }
  std::uint64_t Available() const override { return budget_ - reserved_; }
  std::vector<std::pair<std::string, std::uint64_t>> asked;

 private:
  std::uint64_t budget_;
  std::uint64_t reserved_ = 0;
};

TEST_F(PlannerTest, APlanReservesItsBuffersFirstAndItsTracesStayWithinTheirAllowance) {
  const PlanResult unbounded = Plan(request_);
  // Plenty: the same plan, with the snapshot, the per-ray buffers and the traces reserved first.
  CountedMemory plenty(std::uint64_t(1) << 32);
  PlanRequest request = request_;
  request.memory = &plenty;
  const PlanResult bounded = Plan(request);
  ASSERT_EQ(bounded.views.size(), unbounded.views.size());
  for (std::size_t i = 0; i < bounded.views.size(); ++i) {
    EXPECT_EQ(bounded.views[i].score, unbounded.views[i].score) << i;
    EXPECT_EQ(bounded.views[i].candidate_index, unbounded.views[i].candidate_index) << i;
  }
  ASSERT_EQ(plenty.asked.size(), 3u);
  EXPECT_THAT(plenty.asked[0].first, HasSubstr("snapshot of the workspace"));
  // 30 voxels a side and the ring: 5 bytes a cell, and the fast engine's class byte (with the 8
  // bytes of tail it may read).
  EXPECT_EQ(plenty.asked[0].second, 6u * 32 * 32 * 32 + 8);
  EXPECT_THAT(plenty.asked[1].first, HasSubstr("per-ray buffers (768 rays x 3 threads"));
  EXPECT_THAT(plenty.asked[2].first, HasSubstr("the plan's traces"));
  const std::uint64_t snapshot = plenty.asked[0].second;

  // No room for the snapshot: refused before anything is built.
  CountedMemory small(snapshot - 1);
  request.memory = &small;
  Status status = planner_.Plan(model_, sensor_, robot_, request).status();
  EXPECT_EQ(status.code(), StatusCode::kResourceExhausted);
  EXPECT_THAT(status.message(), HasSubstr("snapshot of the workspace"));
  EXPECT_TRUE(small.asked.empty());
  // A model that keeps its snapshot has it counted already (its session's memory): not again.
  PartialModel keeping = model_;
  keeping.KeepSnapshot();
  CountedMemory kept(std::uint64_t(1) << 32);
  request.memory = &kept;
  ASSERT_TRUE(planner_.Plan(keeping, sensor_, robot_, request).ok());
  ASSERT_EQ(kept.asked.size(), 2u);
  EXPECT_THAT(kept.asked[0].first, HasSubstr("per-ray buffers"));

  // A sensor of 128 x 96 rays: a view traces far more voxels than a thread's least allowance,
  // max(4 rays, 512 x (32 + 32 + 32)) voxels of 8 bytes.
  const Sensor large(SensorConfig{128, 96, 58, 45, 0.1, 3.0});
  CountedMemory measure(std::uint64_t(1) << 32);
  request.memory = &measure;
  ASSERT_TRUE(planner_.Plan(model_, large, robot_, request).ok());
  const std::uint64_t fixed = measure.asked[0].second + measure.asked[1].second;
  const std::uint64_t least = 8 * std::max<std::uint64_t>(4 * 128 * 96, 512 * 96);
  // Half of the rest over three threads (the pool's two and the caller) below the least: refused
  // up front, naming the traces.
  CountedMemory short_of_traces(fixed + 6 * least - 4096);
  request.memory = &short_of_traces;
  status = planner_.Plan(model_, large, robot_, request).status();
  EXPECT_EQ(status.code(), StatusCode::kResourceExhausted);
  EXPECT_THAT(status.message(), HasSubstr("the plan's traces: each of 3 threads needs at least"));
  // Just the least: the plan starts, and the first view that passes its allowance stops it.
  CountedMemory least_only(fixed + 6 * least);
  request.memory = &least_only;
  status = planner_.Plan(model_, large, robot_, request).status();
  EXPECT_EQ(status.code(), StatusCode::kResourceExhausted);
  EXPECT_THAT(status.message(), HasSubstr("a view's trace needs more than the plan's memory"));

  // What earlier, larger views left allocated in the walk's kept buffers is not this plan's: the
  // small sensor's plan fits four times its least grant, after the large sensor's plans.
  CountedMemory small_measure(std::uint64_t(1) << 32);
  request.memory = &small_measure;
  ASSERT_TRUE(planner_.Plan(model_, sensor_, robot_, request).ok());
  const std::uint64_t small_fixed = small_measure.asked[0].second + small_measure.asked[1].second;
  const std::uint64_t small_least = 8 * std::max<std::uint64_t>(4 * 32 * 24, 512 * 96);
  ASSERT_TRUE(planner_.Plan(model_, large, robot_, request_).ok());  // the walk keeps its buffers
  CountedMemory fits(small_fixed + 6 * 4 * small_least);
  request.memory = &fits;
  const StatusOr<PlanResult> after_large = planner_.Plan(model_, sensor_, robot_, request);
  ASSERT_TRUE(after_large.ok()) << after_large.status().message();
  EXPECT_EQ(after_large->views.front().score, unbounded.views.front().score);
}

TEST_F(PlannerTest, WhatAStrategyHoldsPerWorkspaceVoxelIsReservedBeforeItRuns) {
  // proximity_count's closeness and distance transform, 33 bytes a cell of 32^3; frontier_clusters'
  // marks, a byte; a greedy set's seen voxels, a byte.
  PlanRequest request = request_;
  request.metric = "proximity_count";
  request.synthesis = "frontier_clusters";
  request.synthesis_params = {};
  request.selection = Selection::kGreedySet;
  request.top_k = 3;
  CountedMemory plenty(std::uint64_t(1) << 32);
  request.memory = &plenty;
  ASSERT_TRUE(planner_.Plan(model_, sensor_, robot_, request).ok());
  ASSERT_GE(plenty.asked.size(), 2u);
  EXPECT_THAT(plenty.asked[1].first,
              HasSubstr("metric, synthesis and selection over the workspace"));
  EXPECT_EQ(plenty.asked[1].second, (33u + 1u + 1u) * 32 * 32 * 32);
  // Without the room for it: refused before the metric or the synthesis runs.
  CountedMemory short_of_it(plenty.asked[0].second + plenty.asked[1].second - 1);
  request.memory = &short_of_it;
  const Status status = planner_.Plan(model_, sensor_, robot_, request).status();
  EXPECT_EQ(status.code(), StatusCode::kResourceExhausted);
  EXPECT_THAT(status.message(), HasSubstr("metric, synthesis and selection over the workspace"));
  // fig, view_sphere and the best views hold nothing of the kind: nothing is asked.
  CountedMemory plain(std::uint64_t(1) << 32);
  PlanRequest best = request_;
  best.memory = &plain;
  ASSERT_TRUE(planner_.Plan(model_, sensor_, robot_, best).ok());
  for (const auto& [what, bytes] : plain.asked) {
    EXPECT_THAT(what, ::testing::Not(HasSubstr("over the workspace")));
  }
}

TEST_F(PlannerTest, StopCheckCancelsOrTimesOut) {
  Status status =
      planner_.Plan(model_, sensor_, robot_, request_, [] { return Status::Cancelled("client"); })
          .status();
  EXPECT_EQ(status.code(), StatusCode::kCancelled);
  // Stopping half way through the evaluation.
  std::atomic<int> polls{0};
  status =
      planner_
          .Plan(model_, sensor_, robot_, request_,
                [&] { return ++polls > 10 ? Status::DeadlineExceeded("deadline") : Status::Ok(); })
          .status();
  EXPECT_EQ(status.code(), StatusCode::kDeadlineExceeded);
}

TEST(FeasibleView, OriginMustNotBeInOccupiedOrUnknownWorkspace) {
  PartialModel model = test::MakeModel(0.1, Box{Vec3(-1, -1, -1), Vec3(1, 1, 1)});
  const FreeFlyer robot;
  const auto view_at = [&](const Vec3& p) {
    const Pose pose = LookAt(p, p + Vec3::UnitX());
    return View{pose, *robot.StateForSensorPose(pose)};
  };
  ASSERT_TRUE(model.SetProbability(test::KeyAt(model, Vec3(0.05, 0.05, 0.05)), 0.2).ok());
  ASSERT_TRUE(model.SetProbability(test::KeyAt(model, Vec3(0.15, 0.05, 0.05)), 0.9).ok());
  ASSERT_TRUE(model.SetProbability(test::KeyAt(model, Vec3(2.05, 0.05, 0.05)), 0.9).ok());
  EXPECT_TRUE(IsFeasibleView(model, robot, view_at(Vec3(0.05, 0.05, 0.05))));   // free
  EXPECT_FALSE(IsFeasibleView(model, robot, view_at(Vec3(0.15, 0.05, 0.05))));  // occupied
  EXPECT_FALSE(IsFeasibleView(model, robot, view_at(Vec3(0.55, 0.05, 0.05))));  // unknown, inside
  EXPECT_TRUE(IsFeasibleView(model, robot, view_at(Vec3(1.55, 0.05, 0.05))));   // outside box
  EXPECT_FALSE(IsFeasibleView(model, robot, view_at(Vec3(2.05, 0.05, 0.05))));  // occupied out
}

}  // namespace
}  // namespace vantage
