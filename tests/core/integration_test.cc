// The dense integration path against OctoMap's insertPointCloud: leaf for leaf the same map.
#include <gtest/gtest.h>

#include "scenes.h"
#include "vantage/thread_pool.h"

namespace vantage {
namespace {

// Every measured voxel of `a` within `box` has the same log-odds in `b`; returns how many.
std::uint64_t ExpectSameLeaves(const PartialModel& a, const PartialModel& b, const KeyBox& box) {
  std::uint64_t voxels = 0, mismatches = 0;
  a.ForEachLeaf(box, [&](const KeyBox& extent, float log_odds) {
    for (int z = extent.min[2]; z <= extent.max[2]; ++z) {
      for (int y = extent.min[1]; y <= extent.max[1]; ++y) {
        for (int x = extent.min[0]; x <= extent.max[0]; ++x) {
          const VoxelKey key{std::uint16_t(x), std::uint16_t(y), std::uint16_t(z)};
          ++voxels;
          if (!b.IsMeasured(key) || b.LogOdds(key) != log_odds) ++mismatches;
        }
      }
    }
  });
  EXPECT_EQ(mismatches, 0u);
  return voxels;
}

TEST(DenseIntegration, MakesTheMapInsertPointCloudMakes) {
  // The default walk is the process's (VANTAGE_RAY_WALK); the scalar one is compared as well.
  RecordProperty("ray_walk", RayWalkName(DefaultRayWalk()));
  const Box workspace{Vec3::Constant(-0.3), Vec3::Constant(0.3)};
  PartialModel dense = test::MakeModel(0.01, workspace);
  PartialModel serial = test::MakeModel(0.01, workspace);
  PartialModel plain = test::MakeModel(0.01, workspace);
  PartialModel scalar = test::MakeModel(0.01, workspace);  // dense, with the scalar walk
  ThreadPool pool(3);
  const Sensor sensor(SensorConfig{64, 48, 58, 45, 0.1, 3.0});
  const Vec3 eyes[] = {Vec3(1, 0, 0.2), Vec3(-0.6, 0.7, -0.3), Vec3(0.1, -0.9, 0.5),
                       Vec3(0.7, 0.7, 0.1)};
  for (int i = 0; i < 4; ++i) {
    // Odd scans also clear along the misses, and a short max range cuts some rays.
    const test::WorldScan scan =
        test::ScanSphere(sensor, LookAt(eyes[i], Vec3::Zero()), Vec3(0, 0, 0.02), 0.16, i % 2 == 1);
    const double max_range = i == 2 ? 0.9 : 1.6;
    IntegrationOptions parallel;
    parallel.pool = &pool;
    const IntegrationStats a =
        dense.Integrate(scan.points, scan.origin, max_range, parallel).value();
    const IntegrationStats b = serial.Integrate(scan.points, scan.origin, max_range).value();
    IntegrationOptions scalar_walk = parallel;
    scalar_walk.walk = RayWalk::kScalar;
    EXPECT_TRUE(scalar.Integrate(scan.points, scan.origin, max_range, scalar_walk).value().dense);
    IntegrationOptions octomap_path;
    octomap_path.dense = false;
    const IntegrationStats c =
        plain.Integrate(scan.points, scan.origin, max_range, octomap_path).value();
    EXPECT_TRUE(a.dense);
    EXPECT_TRUE(b.dense);
    EXPECT_FALSE(c.dense);
    EXPECT_EQ(a.points_beyond_range, c.points_beyond_range);
  }
  const KeyBox everything{*plain.KeyOf(Vec3::Constant(-3)), *plain.KeyOf(Vec3::Constant(3))};
  const std::uint64_t voxels = ExpectSameLeaves(plain, dense, everything);
  EXPECT_EQ(ExpectSameLeaves(dense, plain, everything), voxels);
  EXPECT_EQ(ExpectSameLeaves(serial, plain, everything), voxels);
  EXPECT_EQ(ExpectSameLeaves(scalar, plain, everything), voxels);
  EXPECT_GT(voxels, 30000u);
  const ModelStats a = dense.Stats(), c = plain.Stats();
  EXPECT_EQ(a.occupied, c.occupied);
  EXPECT_EQ(a.free, c.free);
  EXPECT_GT(a.occupied, 500u);
}

// Rays whose components are equal on two or three axes pass exactly through voxel edges and
// corners, where the traversal must pick the axis OctoMap picks (ties go to the later axis).
TEST(DenseIntegration, TiesBetweenAxesGoTheWayOctoMapGoes) {
  const Box workspace{Vec3::Constant(-0.5), Vec3::Constant(0.5)};
  const Vec3 origin = Vec3::Constant(0.0013);
  std::vector<Vec3> points;
  for (const double a : {0.17, -0.23, 0.301, -0.417}) {
    for (const double b : {0.0, 0.11, -0.29, 0.37}) {
      points.push_back(origin + Vec3(a, a, b));
      points.push_back(origin + Vec3(a, b, a));
      points.push_back(origin + Vec3(b, a, a));
      points.push_back(origin + Vec3(a, -a, b));
      points.push_back(origin + Vec3(b, a, -a));
    }
    points.push_back(origin + Vec3(a, a, a));
    points.push_back(origin + Vec3(a, -a, a));
  }
  ThreadPool pool(2);
  PartialModel wide = test::MakeModel(0.01, workspace);
  PartialModel scalar = test::MakeModel(0.01, workspace);
  PartialModel plain = test::MakeModel(0.01, workspace);
  IntegrationOptions options;
  options.pool = &pool;
  EXPECT_TRUE(wide.Integrate(points, origin, -1, options).value().dense);
  options.walk = RayWalk::kScalar;
  EXPECT_TRUE(scalar.Integrate(points, origin, -1, options).value().dense);
  options.dense = false;
  EXPECT_FALSE(plain.Integrate(points, origin, -1, options).value().dense);
  const KeyBox everything{*plain.KeyOf(Vec3::Constant(-1)), *plain.KeyOf(Vec3::Constant(1))};
  const std::uint64_t voxels = ExpectSameLeaves(plain, wide, everything);
  EXPECT_EQ(ExpectSameLeaves(wide, plain, everything), voxels);
  EXPECT_EQ(ExpectSameLeaves(scalar, plain, everything), voxels);
  EXPECT_GT(voxels, 1000u);
}

TEST(DenseIntegration, HugeScansFallBackToInsertPointCloud) {
  PartialModel model = test::MakeModel(0.01, Box{Vec3::Constant(-0.3), Vec3::Constant(0.3)});
  IntegrationOptions options;
  options.max_dense_voxels = 1000;
  const IntegrationStats stats =
      model.Integrate({Vec3(1, 0, 0), Vec3(0, 1, 0)}, Vec3(0, 0, 0.05), -1, options).value();
  EXPECT_FALSE(stats.dense);
  EXPECT_EQ(model.Classify(*model.KeyOf(Vec3(1, 0, 0))), VoxelClass::kOccupied);
}

}  // namespace
}  // namespace vantage
