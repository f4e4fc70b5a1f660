// The contract every registered strategy keeps, run over all of them: a strategy added to the
// registry is tested here the day it is added.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "scenes.h"
#include "vantage/planner.h"
#include "vantage/registry.h"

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
  const FreeFlyer robot;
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
    const StatusOr<PlanResult> result = planner.Plan(scenes[0].model, sensor, robot, request);
    ASSERT_TRUE(result.ok()) << synthesis.name << ": " << result.status().ToString();
    EXPECT_FALSE(result->views.empty()) << synthesis.name;
    for (const ScoredView& view : result->views) EXPECT_TRUE(std::isfinite(view.utility));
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
  const FreeFlyer robot;
  for (const Scene& scene : Scenes()) {
    const WorkspaceGrid grid(scene.model);
    const SynthesisContext context{scene.model, grid, sensor, robot, Vec3::Zero()};
    const auto method = MakeSynthesisMethod(GetParam(), {}).value();
    const std::vector<Pose> a = method->Generate(context, {}).value();
    const std::vector<Pose> b = method->Generate(context, {}).value();
    ASSERT_EQ(a.size(), b.size());
    if (scene.name == "sphere") {
      EXPECT_FALSE(a.empty());
    }
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_TRUE(a[i].matrix().allFinite());
      EXPECT_TRUE(a[i].linear().isUnitary(1e-9));
      EXPECT_NEAR(a[i].linear().determinant(), 1.0, 1e-9);
      EXPECT_TRUE(a[i].isApprox(b[i], 0.0));
    }
  }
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
