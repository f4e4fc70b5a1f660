// A library user's own strategies: registered from outside core, then made and planned with by
// name like the built-in ones; or handed to the planner as instances without registering.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scenes.h"
#include "vantage/planner.h"
#include "vantage/registry.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;

// Rays that end on an occupied voxel, times a weight: the known answer is the view's
// rays_hit_occupied statistic.
class WeightedHits final : public Metric {
 public:
  explicit WeightedHits(double weight) : weight_(weight) {}
  void Add(const ViewTrace& chunk, const EvaluationContext&, VoxelMarks&,
           ScoreSums& sums) const override {
    for (const TracedRay& ray : chunk.rays) sums.counts[0] += ray.hit_occupied ? 1 : 0;
  }
  double Total(const ScoreSums& sums) const override { return weight_ * double(sums.counts[0]); }

 private:
  double weight_;
};

MetricInfo WeightedHitsInfo(const std::string& name) {
  return {name,
          "rays that end on an occupied voxel, weighted",
          {ParamSpec::Double("weight", 2.0, 0.0, 10.0, "the weight of a hit")},
          [](const ParamValues& values) {
            return std::make_unique<WeightedHits>(values.Double("weight"));
          }};
}

// One view: the sensor at a fixed pose, whatever the model.
class FixedView final : public SynthesisMethod {
 public:
  StatusOr<std::vector<Pose>> Generate(const SynthesisContext& context,
                                       const StopCheck&) const override {
    return std::vector<Pose>{LookAt(Vec3(0.9, 0.1, 0.2), context.object_center)};
  }
};

class Registration : public ::testing::Test {
 protected:
  Registration()
      : model_(test::MakeModel(0.02, Box{Vec3::Constant(-0.3), Vec3::Constant(0.3)})),
        sensor_(SensorConfig{32, 24, 58, 45, 0.1, 3.0}),
        pool_(2),
        planner_(pool_) {
    const Pose eye = LookAt(Vec3(1, 0, 0), Vec3::Zero());
    const test::WorldScan scan = test::ScanSphere(sensor_, eye, Vec3::Zero(), 0.15);
    EXPECT_TRUE(model_.Integrate(scan.points, scan.origin, 3.0).ok());
  }

  PartialModel model_;
  Sensor sensor_;
  FreeFlyer robot_;
  ThreadPool pool_;
  Planner planner_;
};

TEST_F(Registration, ARegisteredMetricIsListedMadeAndPlannedWithByName) {
  ASSERT_TRUE(RegisterMetric(WeightedHitsInfo("test_weighted_hits")).ok());
  bool listed = false;
  for (const MetricInfo& info : RegisteredMetrics()) {
    if (info.name != "test_weighted_hits") continue;
    listed = true;
    ASSERT_EQ(info.params.size(), 1u);
    EXPECT_EQ(info.params[0].name, "weight");
  }
  EXPECT_TRUE(listed);
  EXPECT_THAT(MakeMetric("test_weighted_hits", {{"weight", "11"}}).status().message(),
              HasSubstr("parameter 'weight' must be a number in [0, 10]"));

  PlanRequest request;
  request.metric = "test_weighted_hits";
  request.metric_params = {{"weight", "3"}};
  request.synthesis_params = {{"count", "16"}};
  request.top_k = 16;
  const PlanResult plan = planner_.Plan(model_, sensor_, robot_, request).value();
  ASSERT_FALSE(plan.views.empty());
  bool some_hit = false;
  for (const ScoredView& view : plan.views) {
    EXPECT_EQ(view.score, 3.0 * double(view.stats.rays_hit_occupied));
    some_hit = some_hit || view.stats.rays_hit_occupied > 0;
  }
  EXPECT_TRUE(some_hit);
  EXPECT_GE(plan.views.front().score, plan.views.back().score);
}

TEST_F(Registration, ASynthesisMethodRegistersTheSameWay) {
  ASSERT_TRUE(
      RegisterSynthesisMethod({"test_fixed_view",
                               "one fixed view",
                               {},
                               [](const ParamValues&) { return std::make_unique<FixedView>(); }})
          .ok());
  PlanRequest request;
  request.synthesis = "test_fixed_view";
  const PlanResult plan = planner_.Plan(model_, sensor_, robot_, request).value();
  ASSERT_EQ(plan.views.size(), 1u);
  EXPECT_TRUE(plan.views[0].view.sensor_pose.translation().isApprox(Vec3(0.9, 0.1, 0.2)));
}

TEST_F(Registration, BadRegistrationsAreRefusedAndChangeNothing) {
  ASSERT_TRUE(RegisterMetric(WeightedHitsInfo("test_twice")).ok());
  const std::size_t count = RegisteredMetrics().size();
  Status status = RegisterMetric(WeightedHitsInfo("test_twice"));
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("'test_twice' is registered already"));
  EXPECT_THAT(status.message(), HasSubstr("fig"));  // the registered ones are listed
  status = RegisterMetric(WeightedHitsInfo("Has Spaces"));
  EXPECT_THAT(status.message(), HasSubstr("must be lower-case letters, digits and '_'"));
  MetricInfo no_factory = WeightedHitsInfo("test_no_factory");
  no_factory.create = nullptr;
  EXPECT_THAT(RegisterMetric(no_factory).message(), HasSubstr("has no factory"));
  MetricInfo bad_default = WeightedHitsInfo("test_bad_default");
  bad_default.params[0].default_value = "20";
  EXPECT_THAT(RegisterMetric(bad_default).message(), HasSubstr("parameter 'weight'"));
  EXPECT_EQ(RegisteredMetrics().size(), count);
}

TEST_F(Registration, ThePlannerTakesInstancesThatAreNotRegistered) {
  WeightedHits metric(0.5);
  const FixedView synthesis;
  PlanRequest request;
  request.metric = "not_registered";  // not read: the instances are used
  const PlanResult plan =
      planner_.Plan(model_, sensor_, robot_, request, synthesis, metric).value();
  ASSERT_EQ(plan.views.size(), 1u);
  EXPECT_EQ(plan.views[0].score, 0.5 * double(plan.views[0].stats.rays_hit_occupied));
  EXPECT_GT(plan.views[0].stats.rays_hit_occupied, 0u);
  const Planner::Evaluation evaluation =
      planner_
          .Evaluate(model_, sensor_, robot_, {plan.views[0].view.sensor_pose}, metric,
                    EngineKind::kFast)
          .value();
  EXPECT_EQ(evaluation.views[0].score, plan.views[0].score);
}

}  // namespace
}  // namespace vantage
