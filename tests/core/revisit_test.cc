// Why a plan once chose views already taken, and that it no longer does: rays that pass a surface
// voxel's corner on their way to the surface beyond wear it away under OctoMap's update, and a
// view already taken then sees the object's inside through it. With the model's default surface
// update (keep) a surface once seen stays, and a view already taken sees nothing new.
#include <gtest/gtest.h>

#include "scenes.h"
#include "vantage/registry.h"

namespace vantage {
namespace {

const Vec3 kEyes[] = {Vec3(1, 0, 0.2), Vec3(-0.3, 0.95, 0.1), Vec3(0.2, -0.6, 0.8),
                      Vec3(-0.7, -0.5, -0.5)};

class Revisit : public ::testing::Test {
 protected:
  Revisit() : sensor_(SensorConfig{64, 48, 58, 45, 0.1, 3.0}) {}

  // The sphere (0.15 m at the origin, 1 cm voxels) scanned from each eye in turn, rays without a
  // return clearing free space; `after_first` gets the occupied voxels after the first scan.
  PartialModel Scanned(SurfaceUpdate update, std::vector<VoxelKey>* after_first = nullptr) const {
    PartialModel model =
        test::MakeModel(0.01, Box{Vec3::Constant(-0.3), Vec3::Constant(0.3)}, update);
    for (const Vec3& eye : kEyes) {
      const test::WorldScan scan =
          test::ScanSphere(sensor_, LookAt(eye, Vec3::Zero()), Vec3::Zero(), 0.15, true);
      EXPECT_TRUE(model.Integrate(scan.points, scan.origin, 3.0).ok());
      if (after_first != nullptr && after_first->empty()) {
        *after_first = model.VoxelsOfClass(VoxelClass::kOccupied);
      }
    }
    return model;
  }

  Sensor sensor_;
};

TEST_F(Revisit, ASurfaceOnceSeenStaysUnderKeepAndWearsAwayUnderOctomap) {
  for (const SurfaceUpdate update : {SurfaceUpdate::kKeep, SurfaceUpdate::kOctomap}) {
    std::vector<VoxelKey> first;
    const PartialModel model = Scanned(update, &first);
    ASSERT_GT(first.size(), 200u);
    std::size_t worn = 0;
    for (const VoxelKey& key : first) {
      worn += model.Classify(key) == VoxelClass::kOccupied ? 0 : 1;
    }
    if (update == SurfaceUpdate::kKeep) {
      EXPECT_EQ(worn, 0u);
    } else {
      // The cause: the later scans' rays clear voxels the first scan saw as surface.
      EXPECT_GT(worn, 0u);
    }
  }
}

TEST_F(Revisit, AViewAlreadyTakenScoresNoGainForTheVoxelSetMetrics) {
  const PartialModel keep = Scanned(SurfaceUpdate::kKeep);
  const PartialModel octomap = Scanned(SurfaceUpdate::kOctomap);
  for (const char* metric :
       {"fig", "sig", "vuv", "rsv", "unobserved_voxel", "rear_side_entropy", "proximity_count"}) {
    for (const Vec3& eye : kEyes) {
      EXPECT_EQ(test::ScoreView(keep, sensor_, LookAt(eye, Vec3::Zero()), metric), 0.0)
          << metric << " at " << eye.transpose();
    }
  }
  // Under OctoMap's update the first view sees through the worn surface.
  EXPECT_GT(test::ScoreView(octomap, sensor_, LookAt(kEyes[0], Vec3::Zero()), "fig"), 0.0);
  // A view not taken still has something to see.
  EXPECT_GT(test::ScoreView(keep, sensor_, LookAt(Vec3(0, 0, -1), Vec3::Zero()), "fig"), 0.0);
}

TEST_F(Revisit, AHitMakesAVoxelOccupiedWhateverMissesItHad) {
  PartialModel model =
      test::MakeModel(0.1, Box{Vec3::Constant(-0.5), Vec3::Constant(0.5)}, SurfaceUpdate::kKeep);
  const Vec3 voxel(0.05, 0.05, 0.05);
  // Three rays through the voxel to points beyond it: free, down to the clamp.
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(model.Integrate({Vec3(0.45, 0.05, 0.05)}, Vec3(-0.45, 0.05, 0.05), 0).ok());
  }
  EXPECT_EQ(model.Classify(test::KeyAt(model, voxel)), VoxelClass::kFree);
  // One hit in it.
  ASSERT_TRUE(model.Integrate({voxel}, Vec3(-0.45, 0.05, 0.05), 0).ok());
  EXPECT_NEAR(model.Probability(test::KeyAt(model, voxel)), 0.7, 1e-6);
  // More rays through it leave it occupied.
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(model.Integrate({Vec3(0.45, 0.05, 0.05)}, Vec3(-0.45, 0.05, 0.05), 0).ok());
  }
  EXPECT_EQ(model.Classify(test::KeyAt(model, voxel)), VoxelClass::kOccupied);
}

}  // namespace
}  // namespace vantage
