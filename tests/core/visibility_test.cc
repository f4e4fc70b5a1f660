#include "vantage/visibility.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <string>

#include "scenes.h"

namespace vantage {
namespace {

using test::KeyAt;
using test::MakeModel;

Vec3 OnAxis(double x) { return Vec3(x, 0.05, 0.05); }

// A wall at x in [1.0, 1.1) seen along +x through free space, at 0.1 m voxels.
class WallScene : public ::testing::TestWithParam<EngineKind> {
 protected:
  WallScene() : model_(MakeModel(0.1, Box{Vec3(-0.5, -0.5, -0.5), Vec3(2.5, 0.5, 0.5)})) {
    EXPECT_TRUE(model_.Integrate({OnAxis(1.05)}, OnAxis(0.05), -1).ok());
  }

  // The trace of one ray along +x from `eye`.
  ViewTrace TraceOneRay(const Vec3& eye, double min_depth, double max_depth,
                        const Vec3& target = OnAxis(10)) {
    const Sensor sensor(SensorConfig{1, 1, 10, 10, min_depth, max_depth});
    const WorkspaceGrid grid(model_);
    const auto engine = MakeEngine(GetParam(), grid, sensor).value();
    ViewTrace trace;
    engine->Trace(LookAt(eye, target), &trace);
    centres_.clear();
    probabilities_.clear();
    for (const TracedVoxel& voxel : trace.voxels) {
      centres_.push_back(model_.CenterOf(grid.KeyAt(voxel.index)).x());
      probabilities_.push_back(grid.Probability(voxel.index));
    }
    return trace;
  }

  PartialModel model_;
  std::vector<double> centres_;  // x of each traced voxel's centre
  std::vector<double> probabilities_;
};

TEST_P(WallScene, RayVisitsEachVoxelInOrderAndStopsAtTheWall) {
  const ViewTrace trace = TraceOneRay(OnAxis(0.05), 0.0, 3.0);
  ASSERT_EQ(trace.rays.size(), 1u);
  ASSERT_EQ(trace.voxels.size(), 11u);
  EXPECT_TRUE(trace.rays[0].hit_occupied);
  for (int k = 0; k < 11; ++k) {
    EXPECT_NEAR(centres_[k], 0.05 + 0.1 * k, 1e-9) << k;
    EXPECT_EQ(trace.voxels[k].voxel_class, k < 10 ? VoxelClass::kFree : VoxelClass::kOccupied);
  }
  EXPECT_NEAR(probabilities_[10], 0.7, 1e-6);
  EXPECT_NEAR(probabilities_[0], 0.4, 1e-6);
}

TEST_P(WallScene, VoxelsBeforeMinDepthAreNotCounted) {
  const ViewTrace trace = TraceOneRay(OnAxis(0.05), 0.3, 3.0);
  ASSERT_EQ(trace.voxels.size(), 8u);
  EXPECT_NEAR(centres_.front(), 0.35, 1e-9);
  EXPECT_TRUE(trace.rays[0].hit_occupied);
}

TEST_P(WallScene, RayStopsAtMaxDepth) {
  const ViewTrace trace = TraceOneRay(OnAxis(0.05), 0.0, 0.5);
  ASSERT_EQ(trace.voxels.size(), 6u);
  EXPECT_NEAR(centres_.back(), 0.55, 1e-9);
  EXPECT_FALSE(trace.rays[0].hit_occupied);
}

TEST_P(WallScene, OnlyTheWorkspaceIsTraced) {
  // From outside the box the ray starts at the box face x = -0.5.
  const ViewTrace trace = TraceOneRay(OnAxis(-2.05), 0.0, 5.0);
  ASSERT_EQ(trace.voxels.size(), 16u);
  EXPECT_NEAR(centres_.front(), -0.45, 1e-9);
  EXPECT_EQ(trace.voxels.front().voxel_class, VoxelClass::kUnknown);
  EXPECT_DOUBLE_EQ(probabilities_.front(), 0.5);
  EXPECT_TRUE(trace.rays[0].hit_occupied);
  // Looking away from the box sees nothing.
  const ViewTrace away = TraceOneRay(OnAxis(-2.05), 0.0, 5.0, OnAxis(-10));
  ASSERT_EQ(away.rays.size(), 1u);
  EXPECT_TRUE(away.voxels.empty());
  EXPECT_EQ(away.rays[0].begin, away.rays[0].end);
}

TEST_P(WallScene, BeyondTheWallIsHidden) {
  // From the far side the wall is reached through unknown space and hides the free corridor.
  const ViewTrace trace = TraceOneRay(OnAxis(2.45), 0.0, 5.0, OnAxis(-10));
  ASSERT_EQ(trace.voxels.size(), 15u);
  EXPECT_NEAR(centres_.back(), 1.05, 1e-9);
  EXPECT_TRUE(trace.rays[0].hit_occupied);
}

INSTANTIATE_TEST_SUITE_P(BothEngines, WallScene,
                         ::testing::Values(EngineKind::kReference, EngineKind::kFast),
                         [](const auto& param) {
                           return std::string(EngineKindName(param.param));
                         });

TEST(Engines, NamesRoundTrip) {
  EXPECT_EQ(EngineKindFromName("reference").value(), EngineKind::kReference);
  EXPECT_EQ(EngineKindFromName("fast").value(), EngineKind::kFast);
  EXPECT_FALSE(EngineKindFromName("gpu").ok());
}

}  // namespace
}  // namespace vantage

namespace vantage {
namespace {

// Which walk runs is never a guess: the AVX-512 walk wherever this build and CPU have it, unless
// VANTAGE_RAY_WALK=scalar asks for the portable one.
TEST(RayWalks, TheDefaultIsTheWidestAvailableUnlessScalarIsAsked) {
  const char* asked = std::getenv("VANTAGE_RAY_WALK");
  const bool scalar_asked = asked != nullptr && std::string(asked) == "scalar";
  const RayWalk expected =
      !scalar_asked && RayWalkAvailable(RayWalk::kAvx512) ? RayWalk::kAvx512 : RayWalk::kScalar;
  EXPECT_EQ(DefaultRayWalk(), expected);
  EXPECT_TRUE(RayWalkAvailable(RayWalk::kScalar));
  std::cout << "ray walk: " << RayWalkName(DefaultRayWalk()) << " (avx512 "
            << (RayWalkAvailable(RayWalk::kAvx512) ? "available" : "not available") << ")\n";
  RecordProperty("ray_walk", RayWalkName(DefaultRayWalk()));
}

TEST(RayWalks, AWalkThatCannotRunFallsBackToTheScalarOne) {
  const PartialModel model = test::MakeModel(0.05, Box{Vec3::Constant(-0.2), Vec3::Constant(0.2)});
  const WorkspaceGrid grid(model);
  const Sensor sensor(SensorConfig{4, 3, 60, 45, 0.1, 3.0});
  const FastEngine engine(grid, sensor, RayWalk::kAvx512);
  EXPECT_EQ(engine.walk(),
            RayWalkAvailable(RayWalk::kAvx512) ? RayWalk::kAvx512 : RayWalk::kScalar);
  EXPECT_STREQ(RayWalkName(RayWalk::kScalar), "scalar");
  EXPECT_STREQ(RayWalkName(RayWalk::kAvx512), "avx512");
}

}  // namespace
}  // namespace vantage
