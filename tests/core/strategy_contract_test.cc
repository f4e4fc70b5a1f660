// The contract every registered strategy keeps, run over all of them: a strategy added to the
// registry is tested here the day it is added.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "scenes.h"
#include "vantage/planner.h"
#include "vantage/registry.h"
#include "vantage/robots.h"
#include "vantage/visibility.h"

namespace vantage {
namespace {

std::string Format(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

// Scenes: a sphere scanned from two sides, and a bare model with one measurement.
struct Scene {
  std::string name;
  PartialModel model;
};

std::vector<Scene> Scenes() {
  std::vector<Scene> scenes;
  const Box box{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3)};
  const Sensor sensor(SensorConfig{48, 36, 58, 45, 0.1, 3.0});
  PartialModel sphere = test::MakeModel(0.02, box);
  for (const Vec3& eye : {Vec3(1, 0, 0.3), Vec3(0, -1, -0.2)}) {
    const test::WorldScan scan =
        test::ScanSphere(sensor, LookAt(eye, Vec3::Zero()), Vec3::Zero(), 0.15);
    EXPECT_TRUE(sphere.Integrate(scan.points, scan.origin, 3.0).ok());
  }
  scenes.push_back({"sphere", std::move(sphere)});
  PartialModel bare = test::MakeModel(0.02, box);
  EXPECT_TRUE(bare.SetProbability(test::KeyAt(bare, Vec3(0.29, 0.29, 0.29)), 0.2).ok());
  scenes.push_back({"bare", std::move(bare)});
  return scenes;
}

// The robots every synthesis method is run with: most place views anywhere (the free flyer), some
// sample a robot's states (a turntable with a rail, 1 m from the centre).
std::vector<std::shared_ptr<const Robot>> Robots() {
  RobotConfig turntable;
  turntable.kind = RobotKind::kTurntable;
  turntable.turntable.sensor_pose = LookAt(Vec3(1, 0, 0.2), Vec3::Zero());
  turntable.turntable.rail_min = -0.3, turntable.turntable.rail_max = 0.3;
  return {std::make_shared<FreeFlyer>(), MakeRobot(turntable).value()};
}

// Every method plans with at least one of Robots(); the others it may refuse with a clear
// invalid_argument, never anything else.
bool Refuses(const Status& status) {
  return status.code() == StatusCode::kInvalidArgument && !status.message().empty();
}

std::vector<Pose> Views() {
  return {LookAt(Vec3(1, 0, 0), Vec3::Zero()), LookAt(Vec3(-0.7, 0.7, 0.2), Vec3::Zero()),
          LookAt(Vec3(0, 0, 1.2), Vec3(0.05, 0, 0)), LookAt(Vec3(0.4, 0.4, 0.4), Vec3::Zero())};
}

class EveryMetric : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryMetric, IsFiniteNonNegativeAndDeterministic) {
  const Sensor sensor(SensorConfig{32, 24, 58, 45, 0.1, 3.0});
  for (const Scene& scene : Scenes()) {
    for (const Pose& pose : Views()) {
      const double a = test::ScoreView(scene.model, sensor, pose, GetParam());
      const double b = test::ScoreView(scene.model, sensor, pose, GetParam());
      EXPECT_TRUE(std::isfinite(a)) << scene.name;
      EXPECT_GE(a, 0.0) << scene.name;
      EXPECT_EQ(a, b) << scene.name;
    }
  }
}

TEST_P(EveryMetric, ScoresZeroWhenTheViewSeesNothing) {
  const Sensor sensor(SensorConfig{32, 24, 58, 45, 0.1, 3.0});
  for (const Scene& scene : Scenes()) {
    const Pose away = LookAt(Vec3(1, 0, 0), Vec3(3, 0, 0));
    EXPECT_EQ(test::ScoreView(scene.model, sensor, away, GetParam()), 0.0) << scene.name;
  }
}

TEST_P(EveryMetric, PlansWithEverySynthesisMethod) {
  const Sensor sensor(SensorConfig{16, 12, 58, 45, 0.1, 3.0});
  ThreadPool pool(2);
  const Planner planner(pool);
  const std::vector<Scene> scenes = Scenes();
  for (const SynthesisInfo& synthesis : RegisteredSynthesisMethods()) {
    PlanRequest request;
    request.metric = GetParam();
    request.synthesis = synthesis.name;
    // A few candidates where the method takes a count.
    for (const ParamSpec& spec : synthesis.params) {
      if (spec.name == "count") request.synthesis_params["count"] = "12";
    }
    int planned = 0;
    for (const auto& robot : Robots()) {
      const StatusOr<PlanResult> result = planner.Plan(scenes[0].model, sensor, *robot, request);
      if (!result.ok()) {
        EXPECT_TRUE(Refuses(result.status()))
            << synthesis.name << " with " << robot->name() << ": " << result.status().ToString();
        continue;
      }
      if (!result->views.empty()) ++planned;
      for (const ScoredView& view : result->views) {
        EXPECT_TRUE(std::isfinite(view.utility));
        EXPECT_TRUE(robot->IsFeasible(view.view.state)) << synthesis.name;
      }
    }
    EXPECT_GE(planned, 1) << synthesis.name << " planned no view with any robot";
  }
}

// A view is scored a band of rows at a time (Metric::Add per chunk, then Total): however the bands
// are cut, on every engine and walk, the score is the whole trace's, to the last bit.
TEST_P(EveryMetric, ScoresAViewAlikeHoweverItsRaysAreChunked) {
  const Sensor sensor(SensorConfig{32, 24, 58, 45, 0.1, 3.0});
  std::unique_ptr<Metric> metric = MakeMetric(GetParam(), {}).value();
  for (const Scene& scene : Scenes()) {
    const WorkspaceGrid grid(scene.model);
    const EvaluationContext context{grid, sensor, scene.model.config().band};
    ASSERT_TRUE(metric->Prepare(context, {}).ok());
    VoxelMarks marks(grid.size());
    std::vector<std::unique_ptr<VisibilityEngine>> engines;
    engines.push_back(std::make_unique<ReferenceEngine>(grid, sensor));
    for (const RayWalk walk : {RayWalk::kScalar, RayWalk::kAvx512}) {
      if (RayWalkAvailable(walk))
        engines.push_back(std::make_unique<FastEngine>(grid, sensor, walk));
    }
    for (const Pose& pose : Views()) {
      ViewTrace whole;
      engines.front()->Trace(pose, &whole);
      marks.Reset();
      const double expected = metric->Score(whole, context, marks);
      for (const auto& engine : engines) {
        for (const int rows : {1, 2, 7, 24}) {
          ScoreSums sums;
          marks.Reset();
          ViewTrace chunk;
          std::size_t rays = 0;
          ASSERT_TRUE(engine->TraceInChunks(pose, rows, &chunk, nullptr, [&](ViewTrace& band) {
            rays += band.rays.size();
            metric->Add(band, context, marks, sums);
          }));
          EXPECT_EQ(rays, sensor.rays().size());
          EXPECT_EQ(metric->Total(sums), expected)
              << scene.name << ", " << rows << " rows a chunk: " << Format(metric->Total(sums))
              << " against " << Format(expected);
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryMetric, [] {
  std::vector<std::string> names;
  for (const MetricInfo& entry : RegisteredMetrics()) names.push_back(entry.name);
  return ::testing::ValuesIn(names);
}());

class EverySynthesisMethod : public ::testing::TestWithParam<std::string> {};

TEST_P(EverySynthesisMethod, GivesDeterministicRigidPoses) {
  const Sensor sensor(SensorConfig{});
  int views_of_the_sphere = 0;
  for (const auto& robot : Robots()) {
    for (const Scene& scene : Scenes()) {
      const WorkspaceGrid grid(scene.model);
      const SynthesisContext context{scene.model, grid, sensor, *robot, Vec3::Zero()};
      const auto method = MakeSynthesisMethod(GetParam(), {}).value();
      const StatusOr<std::vector<View>> a = method->GenerateViews(context, {});
      if (!a.ok()) {
        EXPECT_TRUE(Refuses(a.status())) << robot->name() << ": " << a.status().ToString();
        continue;
      }
      const std::vector<View> b = method->GenerateViews(context, {}).value();
      const std::vector<Pose> poses = method->Generate(context, {}).value();
      ASSERT_EQ(a->size(), b.size());
      ASSERT_EQ(a->size(), poses.size());
      if (scene.name == "sphere") views_of_the_sphere += int(a->size());
      for (std::size_t i = 0; i < a->size(); ++i) {
        const Pose& pose = (*a)[i].sensor_pose;
        EXPECT_TRUE(pose.matrix().allFinite());
        EXPECT_TRUE(pose.linear().isUnitary(1e-9));
        EXPECT_NEAR(pose.linear().determinant(), 1.0, 1e-9);
        EXPECT_TRUE(pose.isApprox(b[i].sensor_pose, 0.0));
        EXPECT_TRUE(pose.isApprox(poses[i], 0.0));
        EXPECT_EQ((*a)[i].state, b[i].state);
        // A state given with a view is the robot's state for that pose.
        if (!(*a)[i].state.empty()) {
          EXPECT_TRUE(robot->SensorPose((*a)[i].state).isApprox(pose, 1e-12));
        }
      }
    }
  }
  EXPECT_GT(views_of_the_sphere, 0);
}

INSTANTIATE_TEST_SUITE_P(Registry, EverySynthesisMethod, [] {
  std::vector<std::string> names;
  for (const SynthesisInfo& entry : RegisteredSynthesisMethods()) names.push_back(entry.name);
  return ::testing::ValuesIn(names);
}());

// Parameters of every strategy: documented, defaults valid, bounds inclusive, beyond rejected.
template <typename Info, typename Make>
void CheckParameters(const std::vector<Info>& infos, const Make& make) {
  for (const Info& info : infos) {
    EXPECT_FALSE(info.description.empty()) << info.name;
    EXPECT_TRUE(make(info.name, ParamMap{}).ok()) << info.name;
    for (const ParamSpec& spec : info.params) {
      EXPECT_FALSE(spec.description.empty()) << info.name << "." << spec.name;
      if (spec.type != ParamType::kInt && spec.type != ParamType::kDouble) continue;
      const auto text = [&](double v) {
        return spec.type == ParamType::kInt ? std::to_string(std::int64_t(v)) : Format(v);
      };
      EXPECT_TRUE(make(info.name, ParamMap{{spec.name, text(spec.min)}}).ok())
          << info.name << "." << spec.name;
      EXPECT_TRUE(make(info.name, ParamMap{{spec.name, text(spec.max)}}).ok())
          << info.name << "." << spec.name;
      const double step = spec.type == ParamType::kInt ? 1.0 : 1e-6 * (1 + std::abs(spec.max));
      const Status above = make(info.name, ParamMap{{spec.name, text(spec.max + step)}}).status();
      EXPECT_EQ(above.code(), StatusCode::kInvalidArgument) << info.name << "." << spec.name;
      EXPECT_THAT(above.message(), ::testing::HasSubstr(spec.name));
      const Status below = make(info.name, ParamMap{{spec.name, text(spec.min - step)}}).status();
      EXPECT_EQ(below.code(), StatusCode::kInvalidArgument) << info.name << "." << spec.name;
    }
  }
}

TEST(EveryStrategy, ParametersAreDeclaredAndEnforced) {
  CheckParameters(RegisteredMetrics(), [](const std::string& name, const ParamMap& params) {
    return MakeMetric(name, params);
  });
  CheckParameters(RegisteredSynthesisMethods(),
                  [](const std::string& name, const ParamMap& params) {
                    return MakeSynthesisMethod(name, params);
                  });
}

}  // namespace
}  // namespace vantage
