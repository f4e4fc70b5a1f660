// Each metric on scenes whose value can be worked out by hand.
#include <gtest/gtest.h>
#include <octomap/octomap_utils.h>

#include <cmath>

#include "scenes.h"

namespace vantage {
namespace {

using test::KeyAt;
using test::MakeModel;
using test::ScoreView;

const double kLn2 = std::log(2.0);

// A probability as the tree stores it (float log-odds).
double Stored(double probability) {
  return octomap::probability(float(octomap::logodds(probability)));
}

// Three voxels stacked along z at 0.1 m: z in [0, 0.1), [0.1, 0.2), [0.2, 0.3); one ray up the
// column from below.
class Column : public ::testing::Test {
 protected:
  Column() : model_(MakeModel(0.1, Box{Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.3)})) {}

  double Score(const std::string& metric, int rays = 1, const ParamMap& params = {}) {
    // `rays` rays side by side with a tiny field of view, all through the same voxels.
    const Sensor sensor(SensorConfig{rays, 1, 0.001, 0.001, 0.1, 3.0});
    return ScoreView(model_, sensor, LookAt(Vec3(0.05, 0.05, -1), Vec3(0.05, 0.05, 1)), metric,
                     params);
  }
  void Set(int z, double probability) {
    ASSERT_TRUE(
        model_.SetProbability(KeyAt(model_, Vec3(0.05, 0.05, 0.05 + 0.1 * z)), probability).ok());
  }

  PartialModel model_;
};

TEST_F(Column, ThreeUnmeasuredVoxels) {
  EXPECT_NEAR(Score("sig"), 3 * kLn2, 1e-12);
  EXPECT_NEAR(Score("fig"), 3 * kLn2, 1e-12);
  EXPECT_DOUBLE_EQ(Score("vuv"), 1);
  EXPECT_DOUBLE_EQ(Score("rsv"), 0);
  // Visibility 1, 1/2, 1/4 along the ray.
  EXPECT_NEAR(Score("occlusion_aware"), 1.75 * kLn2, 1e-12);
  EXPECT_NEAR(Score("unobserved_voxel"), 1.75, 1e-12);
  EXPECT_DOUBLE_EQ(Score("rear_side_entropy"), 0);  // no ray ends on occupied
  EXPECT_DOUBLE_EQ(Score("average_entropy"), 0);
  EXPECT_DOUBLE_EQ(Score("proximity_count"), 0);  // nothing occupied
  EXPECT_DOUBLE_EQ(Score("voxel_amount_tradeoff"), 0);
}

TEST_F(Column, OverlappingRaysCountOncePerRayForSigAndOnceForFig) {
  EXPECT_NEAR(Score("sig", 2), 6 * kLn2, 1e-12);
  EXPECT_NEAR(Score("fig", 2), 3 * kLn2, 1e-12);
  EXPECT_DOUBLE_EQ(Score("vuv", 2), 1);
  EXPECT_DOUBLE_EQ(Score("rsv", 2), 0);
}

TEST_F(Column, OccupiedTopBehindTwoUnknowns) {
  Set(2, 0.9);
  const double h9 = Entropy(Stored(0.9));
  EXPECT_NEAR(Score("sig"), 2 * kLn2, 1e-12);
  EXPECT_NEAR(Score("fig"), 2 * kLn2, 1e-12);
  EXPECT_DOUBLE_EQ(Score("vuv"), 1);
  EXPECT_DOUBLE_EQ(Score("rsv"), 1);
  EXPECT_DOUBLE_EQ(Score("rsv", 3), 3);
  EXPECT_NEAR(Score("occlusion_aware"), kLn2 + 0.5 * kLn2 + 0.25 * h9, 1e-9);
  EXPECT_NEAR(Score("unobserved_voxel"), 1.5, 1e-12);
  EXPECT_NEAR(Score("rear_side_entropy"), 1.5 * kLn2, 1e-12);
  EXPECT_NEAR(Score("average_entropy"), (2 * kLn2 + h9) / 3, 1e-9);
  // d_occ is 0.1 m for the middle voxel and 0.2 m for the bottom one: only the middle one is
  // within d_max = 0.15 m, with visibility 1/2.
  EXPECT_NEAR(Score("proximity_count", 1, {{"max_distance", "0.15"}}), 0.5 * 0.05, 1e-6);
}

TEST_F(Column, AKnownVoxelBreaksTheRearSideRun) {
  Set(1, 0.2);  // free between the unknown bottom and the occupied top
  Set(2, 0.9);
  EXPECT_DOUBLE_EQ(Score("rsv"), 0);
  EXPECT_DOUBLE_EQ(Score("rear_side_entropy"), 0);
  EXPECT_NEAR(Score("unobserved_voxel"), 1.0, 1e-12);
}

TEST_F(Column, FreeVoxelsAreNotInformation) {
  Set(0, 0.2);
  Set(1, 0.2);
  Set(2, 0.2);
  EXPECT_DOUBLE_EQ(Score("sig"), 0);
  EXPECT_DOUBLE_EQ(Score("fig"), 0);
  EXPECT_DOUBLE_EQ(Score("vuv"), 0);
  EXPECT_DOUBLE_EQ(Score("unobserved_voxel"), 0);
  // Free voxels still carry entropy for the occlusion-aware sum: H(0.2)(1 + 0.8 + 0.8^2).
  const double p2 = Stored(0.2);
  EXPECT_NEAR(Score("occlusion_aware"), Entropy(p2) * (1 + (1 - p2) + (1 - p2) * (1 - p2)), 1e-12);
}

// Two columns side by side, x in [0, 0.1) and [0.1, 0.2); a 2 x 1 sensor with one ray up each.
class TwoColumns : public ::testing::Test {
 protected:
  TwoColumns() : model_(MakeModel(0.1, Box{Vec3(0, 0, 0), Vec3(0.2, 0.1, 0.3)})) {}

  double Score(const std::string& metric, const ParamMap& params = {}) {
    // Rays leave at +-tan(5 deg) ~ 0.0875 x per unit z and stay in their columns for z < 0.3.
    const Sensor sensor(SensorConfig{2, 1, 20, 1, 0.1, 3.0});
    return ScoreView(model_, sensor, LookAt(Vec3(0.1, 0.05, -1), Vec3(0.1, 0.05, 1)), metric,
                     params);
  }
  void Set(int x, int z, double probability) {
    ASSERT_TRUE(
        model_
            .SetProbability(KeyAt(model_, Vec3(0.05 + 0.1 * x, 0.05, 0.05 + 0.1 * z)), probability)
            .ok());
  }

  PartialModel model_;
};

TEST_F(TwoColumns, VoxelAmountTradeoffFollowsTheAreaFactor) {
  // One ray meets occupied surface through free space; the other meets nothing known.
  Set(0, 0, 0.2);
  Set(0, 1, 0.9);
  // f_occ = 0.5 with alpha 0.2: F = (-2x^3 + 3(a+1)x^2 - 6ax + 3a - 1) / (a-1)^3.
  const double f_occ = (-0.25 + 0.9 - 0.6 + 0.6 - 1) / -0.512;
  EXPECT_NEAR(Score("voxel_amount_tradeoff"), f_occ, 1e-12);
  // Now the second ray meets an occplane voxel (unknown, beside occupied, behind free).
  Set(1, 0, 0.2);
  const double f_occplane = -2 * 0.125 / 0.512 + 3 * 0.25 / 0.64;  // x = 0.5 <= a = 0.8
  EXPECT_NEAR(Score("voxel_amount_tradeoff"), f_occ + f_occplane, 1e-12);
  // At the desired shares the factor peaks at 1 each.
  EXPECT_NEAR(Score("voxel_amount_tradeoff", {{"alpha_occupied", "0.5"}, {"alpha_unknown", "0.5"}}),
              2.0, 1e-12);
}

TEST(Entropy, IsDefinedEverywhere) {
  EXPECT_DOUBLE_EQ(Entropy(0.0), 0.0);
  EXPECT_DOUBLE_EQ(Entropy(1.0), 0.0);
  EXPECT_NEAR(Entropy(0.5), kLn2, 1e-15);
  EXPECT_NEAR(Entropy(0.3), Entropy(0.7), 1e-15);
}

}  // namespace
}  // namespace vantage

namespace vantage {
namespace {

// A mark holds for its view only, however many views come between: the byte epochs wrap every
// 255 views, and a mark left from before a wrap must not count again.
TEST(VoxelMarks, AMarkFromAnEarlierViewNeverCounts) {
  for (int views_between = 1; views_between <= 600; ++views_between) {
    VoxelMarks marks(16);
    marks.Reset();
    ASSERT_TRUE(marks.Mark(9));
    ASSERT_FALSE(marks.Mark(9));
    for (int view = 0; view < views_between; ++view) marks.Reset();
    ASSERT_TRUE(marks.Mark(9)) << views_between;
    ASSERT_EQ(marks.MarkCount(9), 0u) << views_between;
    ASSERT_EQ(marks.MarkCount(3), 1u) << views_between;
    ASSERT_EQ(marks.MarkCount(3), 0u) << views_between;
  }
}

}  // namespace
}  // namespace vantage
