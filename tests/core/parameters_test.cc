#include "vantage/parameters.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "vantage/registry.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;

const std::vector<ParamSpec>& Specs() {
  static const std::vector<ParamSpec> specs = {
      ParamSpec::Int("count", 10, 1, 100, "how many"),
      ParamSpec::Double("radius", 0.5, 0.1, 2.0, "how far"),
      ParamSpec::Bool("fast", false, "hurry"),
      ParamSpec::Choice("shape", "shell", {"shell", "box"}, "where"),
  };
  return specs;
}

TEST(ParseParams, DefaultsFillEveryParameter) {
  const ParamValues values = ParseParams("m", Specs(), {}).value();
  EXPECT_EQ(values.Int("count"), 10);
  EXPECT_DOUBLE_EQ(values.Double("radius"), 0.5);
  EXPECT_FALSE(values.Bool("fast"));
  EXPECT_EQ(values.Choice("shape"), "shell");
  EXPECT_EQ(values.AsText().size(), 4u);
}

TEST(ParseParams, GivenValuesOverrideDefaults) {
  const ParamValues values =
      ParseParams("m", Specs(),
                  {{"count", "100"}, {"radius", "1e-1"}, {"fast", "true"}, {"shape", "box"}})
          .value();
  EXPECT_EQ(values.Int("count"), 100);
  EXPECT_DOUBLE_EQ(values.Double("radius"), 0.1);
  EXPECT_TRUE(values.Bool("fast"));
  EXPECT_EQ(values.Choice("shape"), "box");
}

TEST(ParseParams, UnknownKeyNamesItAndListsTheAvailableOnes) {
  const Status status = ParseParams("metric 'x'", Specs(), {{"radious", "1"}}).status();
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("metric 'x'"));
  EXPECT_THAT(status.message(), HasSubstr("'radious'"));
  EXPECT_THAT(status.message(), HasSubstr("count, radius, fast, shape"));
}

TEST(ParseParams, UnparsableValuesAreRejectedWithTheAllowedRange) {
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, std::string>>{{"count", "ten"},
                                                        {"count", "1.5"},
                                                        {"count", "3x"},
                                                        {"radius", "abc"},
                                                        {"radius", "nan"},
                                                        {"radius", ""},
                                                        {"fast", "yes"},
                                                        {"shape", "cube"}}) {
    const Status status = ParseParams("m", Specs(), {{key, value}}).status();
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument) << key << "=" << value;
    EXPECT_THAT(status.message(), HasSubstr("'" + key + "'"));
    EXPECT_THAT(status.message(), HasSubstr("got '" + value + "'"));
  }
}

TEST(ParseParams, OutOfRangeValuesAreRejected) {
  Status status = ParseParams("m", Specs(), {{"count", "0"}}).status();
  EXPECT_THAT(status.message(), HasSubstr("an integer in [1, 100]"));
  status = ParseParams("m", Specs(), {{"radius", "2.5"}}).status();
  EXPECT_THAT(status.message(), HasSubstr("a number in [0.1, 2]"));
  status = ParseParams("m", Specs(), {{"shape", "cube"}}).status();
  EXPECT_THAT(status.message(), HasSubstr("one of: shell, box"));
  EXPECT_TRUE(ParseParams("m", Specs(), {{"count", "1"}, {"radius", "2"}}).ok());
}

TEST(Registry, UnknownMetricListsTheAvailableOnes) {
  const Status status = MakeMetric("entropy", {}).status();
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("unknown metric 'entropy'"));
  for (const MetricInfo& info : RegisteredMetrics()) {
    EXPECT_THAT(status.message(), HasSubstr(info.name));
  }
}

TEST(Registry, UnknownSynthesisMethodListsTheAvailableOnes) {
  const Status status = MakeSynthesisMethod("grid", {}).status();
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("available: frontier_clusters, frontier_normals, random, state_space, view_sphere"));
}

TEST(Registry, ParameterErrorsNameTheStrategyAndKey) {
  Status status = MakeMetric("fig", {{"alpha", "1"}}).status();
  EXPECT_THAT(status.message(), HasSubstr("metric 'fig': unknown parameter 'alpha'"));
  EXPECT_THAT(status.message(), HasSubstr("takes no parameters"));
  status = MakeSynthesisMethod("view_sphere", {{"radius", "-1"}}).status();
  EXPECT_THAT(status.message(), HasSubstr("synthesis method 'view_sphere': parameter 'radius'"));
}

// The published strategies are there (others may be added: a file each, or registered by users),
// and the lists are in name order.
TEST(Registry, ListsEveryPublishedStrategyInNameOrder) {
  std::vector<std::string> metrics;
  for (const MetricInfo& info : RegisteredMetrics()) metrics.push_back(info.name);
  EXPECT_THAT(metrics,
              ::testing::IsSupersetOf({"average_entropy", "fig", "occlusion_aware",
                                       "proximity_count", "rear_side_entropy", "rsv", "sig",
                                       "unobserved_voxel", "voxel_amount_tradeoff", "vuv"}));
  EXPECT_TRUE(std::is_sorted(metrics.begin(), metrics.end()));
  std::vector<std::string> methods;
  for (const SynthesisInfo& info : RegisteredSynthesisMethods()) methods.push_back(info.name);
  EXPECT_THAT(methods, ::testing::IsSupersetOf({"frontier_normals", "random", "view_sphere"}));
  EXPECT_TRUE(std::is_sorted(methods.begin(), methods.end()));
}

}  // namespace
}  // namespace vantage
