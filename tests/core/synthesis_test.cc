#include <gtest/gtest.h>

#include <cmath>

#include "scenes.h"
#include "vantage/registry.h"

namespace vantage {
namespace {

using test::KeyAt;
using test::MakeModel;

class SynthesisTest : public ::testing::Test {
 protected:
  SynthesisTest()
      : model_(MakeModel(0.05, Box{Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5)})),
        grid_(model_),
        sensor_(SensorConfig{}) {}

  std::vector<Pose> Generate(const std::string& name, const ParamMap& params) {
    const SynthesisContext context{model_, grid_, sensor_, robot_, centre_};
    return MakeSynthesisMethod(name, params).value()->Generate(context, {}).value();
  }

  PartialModel model_;
  WorkspaceGrid grid_;
  Sensor sensor_;
  FreeFlyer robot_;
  Vec3 centre_ = Vec3(0.1, -0.2, 0.3);
};

bool LooksAt(const Pose& pose, const Vec3& target) {
  return pose.linear().col(2).isApprox((target - pose.translation()).normalized(), 1e-9);
}

TEST_F(SynthesisTest, ViewSphereViewsSitOnTheSphereAndLookAtTheCentre) {
  const std::vector<Pose> poses = Generate("view_sphere", {{"radius", "0.8"}, {"count", "50"}});
  ASSERT_EQ(poses.size(), 50u);
  Vec3 mean = Vec3::Zero();
  for (const Pose& pose : poses) {
    EXPECT_NEAR((pose.translation() - centre_).norm(), 0.8, 1e-9);
    EXPECT_TRUE(LooksAt(pose, centre_));
    mean += pose.translation() - centre_;
  }
  // An even spread has its mean at the centre.
  EXPECT_LT((mean / 50).norm(), 0.05);
}

TEST_F(SynthesisTest, ViewSphereHonoursTheMinimumElevation) {
  const std::vector<Pose> poses =
      Generate("view_sphere", {{"count", "30"}, {"min_elevation_deg", "0"}});
  ASSERT_EQ(poses.size(), 30u);
  for (const Pose& pose : poses) EXPECT_GE(pose.translation().z(), centre_.z());
}

TEST_F(SynthesisTest, RandomShellIsSeededAndWithinTheShell) {
  const ParamMap params = {
      {"count", "200"}, {"seed", "7"}, {"min_radius", "0.5"}, {"max_radius", "0.9"}};
  const std::vector<Pose> a = Generate("random", params);
  const std::vector<Pose> b = Generate("random", params);
  ParamMap other = params;
  other["seed"] = "8";
  const std::vector<Pose> c = Generate("random", other);
  ASSERT_EQ(a.size(), 200u);
  double smallest = 10, largest = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(a[i].isApprox(b[i], 0.0));  // bit for bit
    const double r = (a[i].translation() - centre_).norm();
    smallest = std::min(smallest, r);
    largest = std::max(largest, r);
    EXPECT_TRUE(LooksAt(a[i], centre_));
  }
  EXPECT_GE(smallest, 0.5 - 1e-12);
  EXPECT_LE(largest, 0.9 + 1e-12);
  EXPECT_FALSE(a[0].isApprox(c[0], 1e-6));
}

TEST_F(SynthesisTest, RandomBoxStaysInTheBoxAndJitterTiltsTheView) {
  const std::vector<Pose> poses =
      Generate("random",
               {{"count", "100"}, {"region", "box"}, {"half_extent", "0.4"}, {"jitter_deg", "10"}});
  int tilted = 0;
  for (const Pose& pose : poses) {
    EXPECT_LE(((pose.translation() - centre_).array().abs() - 0.4).maxCoeff(), 1e-12);
    const Vec3 to_centre = (centre_ - pose.translation()).normalized();
    const double angle = std::acos(std::min(1.0, pose.linear().col(2).dot(to_centre)));
    EXPECT_LE(angle, 10 * M_PI / 180 + 1e-9);
    tilted += angle > 1e-6 ? 1 : 0;
  }
  EXPECT_GT(tilted, 90);
}

TEST(FrontierNormals, ViewsLieAlongTheNormalAndLookBack) {
  // Occupied O at (0.05, 0.05, 0.05), free above it and above its +x neighbour U: U is then the
  // only unknown voxel with both a free face (+z) and an occupied one (-x).
  PartialModel model = MakeModel(0.1, Box{Vec3(-1, -1, -1), Vec3(1, 1, 1)});
  ASSERT_TRUE(model.SetProbability(KeyAt(model, Vec3(0.05, 0.05, 0.05)), 0.9).ok());
  ASSERT_TRUE(model.SetProbability(KeyAt(model, Vec3(0.05, 0.05, 0.15)), 0.2).ok());
  ASSERT_TRUE(model.SetProbability(KeyAt(model, Vec3(0.15, 0.05, 0.15)), 0.2).ok());
  const std::vector<VoxelKey> frontier = model.FrontierUnknownVoxels();
  ASSERT_EQ(frontier.size(), 1u);
  const Vec3 target = model.CenterOf(frontier[0]);
  EXPECT_TRUE(target.isApprox(Vec3(0.15, 0.05, 0.05)));
  const Vec3 normal = model.Normal(frontier[0]).value();
  EXPECT_TRUE(normal.isApprox(Vec3(0, 0, 1)));

  const WorkspaceGrid grid(model);
  const Sensor sensor(SensorConfig{});
  const FreeFlyer robot;
  const SynthesisContext context{model, grid, sensor, robot, Vec3::Zero()};
  for (const char* cluster : {"0", "0.3"}) {
    const std::vector<Pose> poses =
        MakeSynthesisMethod("frontier_normals", {{"distance", "0.5"}, {"cluster_size", cluster}})
            .value()
            ->Generate(context, {})
            .value();
    ASSERT_EQ(poses.size(), 1u) << cluster;
    EXPECT_TRUE(poses[0].translation().isApprox(target + 0.5 * normal, 1e-9));
    EXPECT_TRUE(LooksAt(poses[0], target));
  }
}

TEST(FrontierNormals, ClusteringMergesNeighbouringFrontierVoxels) {
  // A floor of occupied voxels with free space above, the free layer stopping short of the box
  // edge: the unknown voxels on the floor beyond the free layer's edge are frontier.
  PartialModel model = MakeModel(0.05, Box{Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5)});
  test::FillBox(model, Box{Vec3(-0.5, -0.5, -0.05), Vec3(0.5, 0.5, 0.0)}, 0.9);
  test::FillBox(model, Box{Vec3(-0.2, -0.2, 0.0), Vec3(0.2, 0.2, 0.3)}, 0.2);
  const std::size_t frontier = model.FrontierUnknownVoxels().size();
  ASSERT_GT(frontier, 20u);
  const WorkspaceGrid grid(model);
  const Sensor sensor(SensorConfig{});
  const FreeFlyer robot;
  const SynthesisContext context{model, grid, sensor, robot, Vec3::Zero()};
  const auto count = [&](const ParamMap& params) {
    return MakeSynthesisMethod("frontier_normals", params).value()->Generate(context, {})->size();
  };
  EXPECT_EQ(count({{"cluster_size", "0"}, {"max_candidates", "100000"}}), frontier);
  EXPECT_LT(count({{"cluster_size", "0.2"}}), frontier / 2);
  EXPECT_EQ(count({{"cluster_size", "0"}, {"max_candidates", "5"}}), 5u);
}

}  // namespace
}  // namespace vantage
