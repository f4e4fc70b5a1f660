// The cover of a scan's rays without a return (miss_cover.h): the map the walk makes, voxel for
// voxel and node for node, with rays along voxel faces handed to the walk.
#include "miss_cover.h"

#include <gtest/gtest.h>
#include <octomap/octomap_utils.h>

#include <algorithm>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "scenes.h"
#include "vantage/thread_pool.h"

namespace vantage {
namespace {

constexpr int kKeyOffset = 32768;  // OctoMap's key of coordinate 0's voxel

// The model as an .ot file: every node of the tree, inner ones included, with its log-odds.
std::string FullFile(const PartialModel& model) {
  std::ostringstream out;
  EXPECT_TRUE(model.Save(out, ModelFormat::kFull).ok());
  return out.str();
}

// A byte map over key box [lo, hi] (inclusive).
struct Map {
  Map(const int lo[3], const int hi[3]) {
    for (int axis = 0; axis < 3; ++axis) {
      key_map.lo[axis] = lo[axis];
      key_map.dims[axis] = hi[axis] - lo[axis] + 1;
    }
    key_map.stride[0] = 1;
    key_map.stride[1] = key_map.dims[0];
    key_map.stride[2] = key_map.dims[0] * key_map.dims[1];
    cells.assign(std::size_t(key_map.stride[2] * key_map.dims[2]), 0);
    key_map.cells = cells.data();
    key_map.shared = false;
  }
  std::uint64_t Marked() const {
    std::uint64_t marked = 0;
    for (const std::uint8_t cell : cells) marked += cell != 0 ? 1 : 0;
    return marked;
  }
  std::vector<std::uint8_t> cells;
  internal::KeyMap key_map{};
};

// The keys of [-0.2, 0.2]^3 at 1 cm.
void BoxKeys(int lo[3], int hi[3]) {
  for (int axis = 0; axis < 3; ++axis) lo[axis] = kKeyOffset - 20, hi[axis] = kKeyOffset + 19;
}

TEST(MissCover, ARayThroughARowOfVoxelCentresMarksThatRow) {
  int lo[3], hi[3];
  BoxKeys(lo, hi);
  // From x = 1.005 along -x through the centres of the voxels at y = 0.005, z = 0.005 (keys
  // kKeyOffset): the 40 voxels of that row, and no other.
  const octomap::point3d origin(1.005f, 0.005f, 0.005f);
  const std::vector<octomap::point3d> ends = {origin + octomap::point3d(-3, 0, 0)};
  internal::MissCover cover(origin, ends, 3.0, 0.01, lo, hi, nullptr);
  ASSERT_TRUE(cover.applies());
  ASSERT_TRUE(cover.Prepare({}, /*always=*/true));
  EXPECT_EQ(cover.rays_near(), 1u);
  Map map(lo, hi);
  EXPECT_TRUE(cover.Mark(map.key_map, {}).empty());
  EXPECT_EQ(map.Marked(), 40u);
  for (int x = lo[0]; x <= hi[0]; ++x) {
    const int key[3] = {x, kKeyOffset, kKeyOffset};
    EXPECT_EQ(map.cells[map.key_map.Cell(key)], 1) << "x key " << x;
  }
}

TEST(MissCover, RaysAlongVoxelFacesAreLeftToTheWalk) {
  int lo[3], hi[3];
  BoxKeys(lo, hi);
  // From a voxel corner, rays in the planes of voxel faces and along voxel edges: no voxel is
  // passed robustly, so each voxel near them hands them to the walk.
  const octomap::point3d origin(1.0f, 0.0f, 0.0f);
  const std::vector<octomap::point3d> ends = {origin + octomap::point3d(-3, 0, 0),
                                              origin + octomap::point3d(-3, 0.3f, 0),
                                              origin + octomap::point3d(-3, 0, -0.6f)};
  internal::MissCover cover(origin, ends, 3.0, 0.01, lo, hi, nullptr);
  ASSERT_TRUE(cover.Prepare({}, /*always=*/true));
  Map map(lo, hi);
  EXPECT_EQ(cover.Mark(map.key_map, {}), (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(map.Marked(), 0u);
}

TEST(MissCover, AppliesOnlyFromOutsideTheBoxWithTheBoxInFrontAndRaysPastIt) {
  int lo[3], hi[3];
  BoxKeys(lo, hi);
  const auto applies = [&](const octomap::point3d& origin, double range) {
    const std::vector<octomap::point3d> ends = {origin + octomap::point3d(0, 0, 1)};
    return internal::MissCover(origin, ends, range, 0.01, lo, hi, nullptr).applies();
  };
  EXPECT_TRUE(applies(octomap::point3d(0.6f, 0.1f, 0.0f), 3.0));
  EXPECT_FALSE(applies(octomap::point3d(0.0f, 0.0f, 0.0f), 3.0));    // inside
  EXPECT_FALSE(applies(octomap::point3d(0.215f, 0.0f, 0.0f), 3.0));  // within two voxels
  EXPECT_FALSE(applies(octomap::point3d(0.6f, 0.1f, 0.0f), 0.9));    // rays that end in it
  // Beside a face of a long box: part of the box lies behind the sensor.
  int long_hi[3] = {kKeyOffset + 300, hi[1], hi[2]};
  const octomap::point3d beside(0.5f, 0.3f, 0.0f);
  const std::vector<octomap::point3d> ends = {beside + octomap::point3d(0, -1, 0)};
  EXPECT_FALSE(internal::MissCover(beside, ends, 3.0, 0.01, lo, long_hi, nullptr).applies());
}

// Directions a little short of unit length (within the 1e-3 a scan may have) end their rays short
// of max range: 100 m away at 1 cm, inside the box. The cover leaves such a scan to the walk.
TEST(MissCover, RaysEndingShortOfMaxRangeAreWalked) {
  const Box workspace{Vec3(99.8, -0.05, -0.05), Vec3(99.93, 0.05, 0.05)};
  PartialModel covered = test::MakeModel(0.01, workspace, SurfaceUpdate::kOctomap);
  PartialModel walked = test::MakeModel(0.01, workspace, SurfaceUpdate::kOctomap);
  std::vector<Vec3> misses;
  for (int i = -4; i <= 4; ++i) {
    for (int j = -4; j <= 4; ++j) {
      misses.push_back(0.9992 * Vec3(1, 1e-4 * i, 1e-4 * j).normalized());  // ends at 99.92 m
    }
  }
  IntegrationOptions options;
  options.miss_marking = MissMarking::kCover;
  EXPECT_FALSE(covered.Integrate({}, misses, Vec3::Zero(), 100.0, options).value().covered);
  options.miss_marking = MissMarking::kWalk;
  ASSERT_TRUE(walked.Integrate({}, misses, Vec3::Zero(), 100.0, options).ok());
  EXPECT_TRUE(FullFile(covered) == FullFile(walked));
  EXPECT_FALSE(walked.IsMeasured(*walked.KeyOf(Vec3(99.925, 0.0, 0.0))));  // past the rays' ends
  EXPECT_TRUE(walked.IsMeasured(*walked.KeyOf(Vec3(99.85, 0.0, 0.0))));
}

// Eight scans of a sphere from three eyes, with misses given as directions: free voxels reach
// the clamp, where the cover looks at them no more (the kept snapshot says a mark changes
// nothing). The covered model's tree is the walked one's, node for node, and both are
// insertPointCloud's inside the box.
void ExpectCoveredScansMakeTheWalkedTree(SurfaceUpdate surface_update) {
  const Box workspace{Vec3::Constant(-0.25), Vec3::Constant(0.25)};
  PartialModel covered = test::MakeModel(0.01, workspace, surface_update);
  PartialModel walked = test::MakeModel(0.01, workspace, surface_update);
  covered.KeepSnapshot();
  walked.KeepSnapshot();
  ThreadPool pool(2);
  const Sensor sensor(SensorConfig{160, 120, 58, 45, 0.1, 3.0});
  const Vec3 eyes[] = {Vec3(0.9, 0.1, 0.2), Vec3(-0.5, 0.7, -0.3), Vec3(0.2, -0.8, 0.5)};
  for (int i = 0; i < 8; ++i) {
    const Pose pose = LookAt(eyes[i % 3], Vec3::Zero());
    std::vector<Vec3> points, misses;
    for (const Vec3& ray : sensor.rays()) {
      const Vec3 direction = pose.linear() * ray.normalized();
      if (const auto t = test::RaySphere(eyes[i % 3], direction, Vec3(0.01, 0, 0), 0.12)) {
        points.push_back(eyes[i % 3] + *t * direction);
      } else {
        misses.push_back(direction);
      }
    }
    IntegrationOptions options;
    options.pool = &pool;
    options.miss_marking = MissMarking::kCover;
    EXPECT_TRUE(covered.Integrate(points, misses, eyes[i % 3], 2.5, options).value().covered);
    options.miss_marking = MissMarking::kWalk;
    EXPECT_FALSE(walked.Integrate(points, misses, eyes[i % 3], 2.5, options).value().covered);
    SCOPED_TRACE("scan " + std::to_string(i));
    ASSERT_TRUE(FullFile(covered) == FullFile(walked));
  }
  const float clamped = float(octomap::logodds(covered.config().clamp_min));
  std::uint64_t at_clamp = 0;
  covered.ForEachLeaf(covered.workspace_keys(), [&](const KeyBox& extent, float log_odds) {
    if (log_odds != clamped) return;
    at_clamp += std::uint64_t(extent.max[0] - extent.min[0] + 1) *
                (extent.max[1] - extent.min[1] + 1) * (extent.max[2] - extent.min[2] + 1);
  });
  EXPECT_GT(at_clamp, 10000u);
}

TEST(MissCover, RepeatedScansMakeTheWalkedTreeNodeForNode) {
  ExpectCoveredScansMakeTheWalkedTree(SurfaceUpdate::kOctomap);
}

TEST(MissCover, RepeatedScansMakeTheWalkedTreeUnderTheSurfaceRule) {
  ExpectCoveredScansMakeTheWalkedTree(SurfaceUpdate::kKeep);
}

// A scan with more misses than one thread sorts (over 65 536): the pool's threads sort them in
// parts (a ray put in a wrong bucket would leave voxels unmarked), and the tree is the walk's.
TEST(MissCover, AScanOfManyMissesSortedInPartsMakesTheWalkedTree) {
  std::mt19937_64 random(20261225);
  const Box workspace{Vec3::Constant(-0.25), Vec3::Constant(0.25)};
  PartialModel covered = test::MakeModel(0.01, workspace);
  PartialModel walked = test::MakeModel(0.01, workspace);
  ThreadPool pool(2);
  const Sensor sensor(SensorConfig{400, 300, 58, 45, 0.1, 3.0});
  for (const Vec3& eye : {Vec3(0.8, 0.3, -0.2), Vec3(-0.3, -0.9, 0.4)}) {
    const Pose pose = LookAt(eye, Vec3::Zero());
    std::vector<Vec3> points, misses;
    for (const Vec3& ray : sensor.rays()) {
      const Vec3 direction = pose.linear() * ray.normalized();
      if (const auto t = test::RaySphere(eye, direction, Vec3(0, 0.02, 0), 0.1)) {
        points.push_back(eye + *t * direction);
      } else {
        misses.push_back(direction);
      }
    }
    ASSERT_GT(misses.size(), 65536u);
    // In no order: each bucket gets rays from every part.
    std::shuffle(misses.begin(), misses.end(), random);
    IntegrationOptions options;
    options.pool = &pool;
    options.miss_marking = MissMarking::kCover;
    EXPECT_TRUE(covered.Integrate(points, misses, eye, 2.5, options).value().covered);
    options.miss_marking = MissMarking::kWalk;
    EXPECT_FALSE(walked.Integrate(points, misses, eye, 2.5, options).value().covered);
    ASSERT_TRUE(FullFile(covered) == FullFile(walked));
  }
}

// Random eyes around the box and random directions, some of them along voxel faces and edges
// (components of zero, eyes on voxel corners): the cover and the walk make one tree.
TEST(MissCover, RandomScansWithFaceAndEdgeRaysMakeTheWalkedTree) {
  std::mt19937_64 random(20261224);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Box workspace{Vec3(-0.2, -0.15, -0.1), Vec3(0.2, 0.15, 0.1)};
  ThreadPool pool(2);
  for (int scene = 0; scene < 6; ++scene) {
    Vec3 eye(0.8 * unit(random), 0.8 * unit(random), 0.6 + 0.3 * unit(random));
    if (scene % 2 == 0) eye = (eye / 0.02).array().round() * 0.02;  // on a voxel corner
    std::vector<Vec3> misses;
    for (int i = 0; i < 4000; ++i) {
      Vec3 target(0.25 * unit(random), 0.2 * unit(random), 0.15 * unit(random));
      if (i % 5 == 0) target = (target / 0.02).array().round() * 0.02;  // a voxel corner
      Vec3 direction = target - eye;
      if (i % 7 == 0) direction.x() = 0;  // in a face's plane through the eye
      if (i % 11 == 0) direction.y() = 0;
      if (direction.norm() == 0) continue;
      misses.push_back(direction.normalized());
    }
    PartialModel covered = test::MakeModel(0.02, workspace, SurfaceUpdate::kOctomap);
    PartialModel walked = test::MakeModel(0.02, workspace, SurfaceUpdate::kOctomap);
    IntegrationOptions options;
    options.pool = &pool;
    options.miss_marking = MissMarking::kCover;
    const IntegrationStats stats = covered.Integrate({}, misses, eye, 3.0, options).value();
    options.miss_marking = MissMarking::kWalk;
    ASSERT_TRUE(walked.Integrate({}, misses, eye, 3.0, options).ok());
    SCOPED_TRACE("scene " + std::to_string(scene));
    EXPECT_EQ(stats.covered, (eye.array().abs() > workspace.max.array() + 0.05).any());
    EXPECT_TRUE(FullFile(covered) == FullFile(walked));
  }
}

}  // namespace
}  // namespace vantage
