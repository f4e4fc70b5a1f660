// The dense integration path against OctoMap's insertPointCloud: leaf for leaf the same map.
#include <gtest/gtest.h>
#include <octomap/octomap_types.h>
#include <octomap/octomap_utils.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "model_internal.h"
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

// The model as an .ot file: every node of the tree, inner ones included, with its log-odds.
std::string FullFile(const PartialModel& model) {
  std::ostringstream out;
  EXPECT_TRUE(model.Save(out, ModelFormat::kFull).ok());
  return out.str();
}

// Four scans of a sphere, with each path. Under OctoMap's update the plain path is
// insertPointCloud; under keep (the default) it applies the same rule voxel by voxel as the dense
// one, and both must make one map.
void ExpectEveryPathMakesThePlainPathsMap(SurfaceUpdate update) {
  const Box workspace{Vec3::Constant(-0.3), Vec3::Constant(0.3)};
  PartialModel dense = test::MakeModel(0.01, workspace, update);
  PartialModel serial = test::MakeModel(0.01, workspace, update);
  PartialModel plain = test::MakeModel(0.01, workspace, update);
  PartialModel scalar = test::MakeModel(0.01, workspace, update);  // dense, with the scalar walk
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
    parallel.region = IntegrationRegion::kEverywhere;
    const IntegrationStats a =
        dense.Integrate(scan.points, scan.origin, max_range, parallel).value();
    IntegrationOptions one_thread;
    one_thread.region = IntegrationRegion::kEverywhere;
    const IntegrationStats b =
        serial.Integrate(scan.points, scan.origin, max_range, one_thread).value();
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
  if (update == SurfaceUpdate::kOctomap) {
    // insertPointCloud's tree node for node (its structure, what is pruned, the inner nodes'
    // log-odds), not only leaf for leaf.
    const std::string expected = FullFile(plain);
    EXPECT_TRUE(FullFile(dense) == expected);
    EXPECT_TRUE(FullFile(serial) == expected);
    EXPECT_TRUE(FullFile(scalar) == expected);
  }
  const ModelStats a = dense.Stats(), c = plain.Stats();
  EXPECT_EQ(a.occupied, c.occupied);
  EXPECT_EQ(a.free, c.free);
  EXPECT_GT(a.occupied, 500u);
}

TEST(DenseIntegration, MakesTheMapInsertPointCloudMakes) {
  // The default walk is the process's (VANTAGE_RAY_WALK); the scalar one is compared as well.
  RecordProperty("ray_walk", RayWalkName(DefaultRayWalk()));
  ExpectEveryPathMakesThePlainPathsMap(SurfaceUpdate::kOctomap);
}

TEST(DenseIntegration, KeepsSurfacesAlikeOnEveryPath) {
  ExpectEveryPathMakesThePlainPathsMap(SurfaceUpdate::kKeep);
}

// Eight scans from two eyes in turn: free voxels reach the clamp (updates that change nothing),
// pruned nodes are expanded by a later scan's surface, and a prior box of SetProbability voxels is
// scanned through. The dense path's tree is insertPointCloud's, node for node.
TEST(DenseIntegration, RepeatedScansMakeInsertPointCloudsTreeNodeForNode) {
  const Box workspace{Vec3::Constant(-0.3), Vec3::Constant(0.3)};
  PartialModel dense = test::MakeModel(0.02, workspace, SurfaceUpdate::kOctomap);
  PartialModel plain = test::MakeModel(0.02, workspace, SurfaceUpdate::kOctomap);
  for (PartialModel* model : {&dense, &plain}) {
    test::FillBox(*model, Box{Vec3(0.2, -0.1, -0.1), Vec3(0.3, 0.1, 0.1)}, 0.3);
  }
  ThreadPool pool(2);
  const Sensor sensor(SensorConfig{48, 36, 58, 45, 0.1, 3.0});
  const Vec3 eyes[] = {Vec3(1, 0.05, 0.1), Vec3(0.8, -0.5, -0.2)};
  for (int i = 0; i < 8; ++i) {
    const double radius = i < 4 ? 0.12 : 0.15;  // a grown sphere: voxels that were free are hit
    const test::WorldScan scan =
        test::ScanSphere(sensor, LookAt(eyes[i % 2], Vec3::Zero()), Vec3::Zero(), radius, true);
    IntegrationOptions options;
    options.pool = &pool;
    options.region = IntegrationRegion::kEverywhere;
    EXPECT_TRUE(dense.Integrate(scan.points, scan.origin, 2.0, options).value().dense);
    options.dense = false;
    EXPECT_FALSE(plain.Integrate(scan.points, scan.origin, 2.0, options).value().dense);
    SCOPED_TRACE("scan " + std::to_string(i));
    EXPECT_TRUE(FullFile(dense) == FullFile(plain));
  }
  const KeyBox everything{*plain.KeyOf(Vec3::Constant(-3)), *plain.KeyOf(Vec3::Constant(3))};
  EXPECT_GT(ExpectSameLeaves(plain, dense, everything), 10000u);
  // Free voxels that both eyes see reached the clamp.
  const float clamped = float(octomap::logodds(dense.config().clamp_min));
  std::uint64_t at_clamp = 0;
  dense.ForEachLeaf(
      everything, [&](const KeyBox&, float log_odds) { at_clamp += log_odds == clamped ? 1 : 0; });
  EXPECT_GT(at_clamp, 50u);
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
  // OctoMap's own update, for insertPointCloud's map.
  const SurfaceUpdate octomap = SurfaceUpdate::kOctomap;
  PartialModel wide = test::MakeModel(0.01, workspace, octomap);
  PartialModel scalar = test::MakeModel(0.01, workspace, octomap);
  PartialModel plain = test::MakeModel(0.01, workspace, octomap);
  IntegrationOptions options;
  options.pool = &pool;
  options.region = IntegrationRegion::kEverywhere;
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
  options.region = IntegrationRegion::kEverywhere;
  const IntegrationStats stats =
      model.Integrate({Vec3(1, 0, 0), Vec3(0, 1, 0)}, Vec3(0, 0, 0.05), -1, options).value();
  EXPECT_FALSE(stats.dense);
  EXPECT_EQ(model.Classify(*model.KeyOf(Vec3(1, 0, 0))), VoxelClass::kOccupied);
}

TEST(DenseIntegration, AScanClippedToTheWorkspaceStaysDenseWhateverTheWorkspacesSize) {
  // Clipped, the byte map is the workspace's (a byte a voxel, a sixth of a session's snapshot).
  PartialModel model = test::MakeModel(0.01, Box{Vec3::Constant(-0.3), Vec3::Constant(0.3)});
  PartialModel roomy = model;
  IntegrationOptions options;
  options.max_dense_voxels = 1000;
  options.region = IntegrationRegion::kWorkspace;
  const std::vector<Vec3> points = {Vec3(0.2, 0, 0), Vec3(0, 0.25, 0.1), Vec3(1, 0, 0)};
  const IntegrationStats stats = model.Integrate(points, Vec3(0, 0, 0.05), -1, options).value();
  EXPECT_TRUE(stats.dense);
  EXPECT_TRUE(stats.clipped);
  options.max_dense_voxels = 64ull << 20;
  ASSERT_TRUE(roomy.Integrate(points, Vec3(0, 0, 0.05), -1, options).value().dense);
  const KeyBox everything{*model.KeyOf(Vec3::Constant(-1.5)), *model.KeyOf(Vec3::Constant(1.5))};
  EXPECT_GT(ExpectSameLeaves(model, roomy, everything), 20u);
}

// The voxels measured in `model` outside `box`.
std::uint64_t MeasuredOutside(const PartialModel& model, const KeyBox& box) {
  const KeyBox everything{*model.KeyOf(Vec3::Constant(-20)), *model.KeyOf(Vec3::Constant(20))};
  std::uint64_t outside = 0;
  model.ForEachLeaf(everything, [&](const KeyBox& extent, float) {
    for (int z = extent.min[2]; z <= extent.max[2]; ++z) {
      for (int y = extent.min[1]; y <= extent.max[1]; ++y) {
        for (int x = extent.min[0]; x <= extent.max[0]; ++x) {
          outside +=
              box.Contains(VoxelKey{std::uint16_t(x), std::uint16_t(y), std::uint16_t(z)}) ? 0 : 1;
        }
      }
    }
  });
  return outside;
}

// The workspace box and its one-voxel ring.
KeyBox WorkspaceAndRing(const PartialModel& model) {
  KeyBox ring = model.workspace_keys();
  for (int axis = 0; axis < 3; ++axis) {
    ring.min[axis] = std::uint16_t(ring.min[axis] - 1);
    ring.max[axis] = std::uint16_t(ring.max[axis] + 1);
  }
  return ring;
}

// Integrates `points` (and `misses`) clipped, with each walk, and with insertPointCloud (the misses
// as the far points that give them as directions); inside the box and ring the maps are leaf for
// leaf the same, outside the clipped ones hold nothing. Returns the voxels compared.
std::uint64_t ExpectClippedEqualsInsertPointCloud(const Box& workspace, double resolution,
                                                  const Vec3& origin,
                                                  const std::vector<Vec3>& points,
                                                  const std::vector<Vec3>& far_points,
                                                  double max_range, bool* covered) {
  // The misses as OctoMap finds the direction of a far point: normalised in float.
  const octomap::point3d origin_f(float(origin.x()), float(origin.y()), float(origin.z()));
  std::vector<Vec3> misses;
  for (const Vec3& p : far_points) {
    const octomap::point3d d =
        (octomap::point3d(float(p.x()), float(p.y()), float(p.z())) - origin_f).normalized();
    misses.emplace_back(d.x(), d.y(), d.z());
  }
  std::vector<Vec3> all = points;
  all.insert(all.end(), far_points.begin(), far_points.end());
  PartialModel plain = test::MakeModel(resolution, workspace, SurfaceUpdate::kOctomap);
  IntegrationOptions octomap_path;
  octomap_path.dense = false;
  EXPECT_FALSE(plain.Integrate(all, origin, max_range, octomap_path).value().dense);
  const KeyBox ring = WorkspaceAndRing(plain);
  ThreadPool pool(2);
  std::uint64_t compared = 0;
  for (const RayWalk walk : {RayWalk::kScalar, RayWalk::kAvx512}) {
    SCOPED_TRACE(RayWalkName(walk));
    for (const MissMarking marking :
         {MissMarking::kWalk, MissMarking::kCover, MissMarking::kAuto}) {
      SCOPED_TRACE("miss marking " + std::to_string(int(marking)));
      for (const bool as_directions : {false, true}) {
        if (!as_directions && marking != MissMarking::kWalk) continue;  // no misses to cover
        PartialModel clipped = test::MakeModel(resolution, workspace, SurfaceUpdate::kOctomap);
        IntegrationOptions options;
        options.pool = &pool;
        options.walk = walk;
        options.miss_marking = marking;
        const IntegrationStats stats =
            as_directions ? clipped.Integrate(points, misses, origin, max_range, options).value()
                          : clipped.Integrate(all, origin, max_range, options).value();
        EXPECT_TRUE(stats.clipped);
        EXPECT_EQ(stats.misses, as_directions ? misses.size() : 0u);
        if (marking == MissMarking::kWalk) {
          EXPECT_FALSE(stats.covered);
        }
        *covered = *covered || stats.covered;
        compared = ExpectSameLeaves(plain, clipped, ring);
        EXPECT_EQ(ExpectSameLeaves(clipped, plain, ring), compared);
        EXPECT_EQ(MeasuredOutside(clipped, ring), 0u);
      }
    }
  }
  return compared;
}

// A scan of a sphere from outside the workspace: hits on the sphere (inside the box), hits on a
// wall behind it (outside), misses, and points beyond the range.
TEST(ClippedIntegration, EqualsInsertPointCloudInsideTheBoxAndWritesNothingOutside) {
  const Box workspace{Vec3::Constant(-0.25), Vec3::Constant(0.25)};
  const Sensor sensor(SensorConfig{64, 48, 70, 55, 0.1, 3.0});
  for (const Vec3& eye : {Vec3(1, 0.1, 0.3), Vec3(-0.7, -0.8, 0.2), Vec3(0.05, 0.02, 0.9)}) {
    const Pose pose = LookAt(eye, Vec3::Zero());
    std::vector<Vec3> points, far_points;
    for (const Vec3& ray : sensor.rays()) {
      const Vec3 direction = pose.linear() * ray;
      if (const auto t = test::RaySphere(eye, direction, Vec3(0.02, 0, 0), 0.17)) {
        points.push_back(eye + *t * direction);
      } else if (direction.x() * -eye.x() > 0.45 * eye.norm() * direction.norm()) {
        points.push_back(eye + 2.2 * direction);  // a hit beyond the box, within range
      } else if (ray.y() > 0.2) {
        points.push_back(eye + 4.0 * direction);  // beyond max range: clears only
      } else {
        far_points.push_back(eye + 7.0 * direction);  // a miss
      }
    }
    SCOPED_TRACE("eye " + std::to_string(eye.x()));
    bool covered = false;
    EXPECT_GT(ExpectClippedEqualsInsertPointCloud(workspace, 0.01, eye, points, far_points, 2.5,
                                                  &covered),
              20000u);
    // The sensor is outside the box, which lies in front of it: its misses are covered.
    EXPECT_EQ(covered, !far_points.empty());
  }
}

// Rays that start inside the box, rays along its faces, edges and corners (direction components of
// zero, ties between axes), and rays that only graze the ring.
TEST(ClippedIntegration, HandlesRaysFromInsideAndAlongFacesEdgesAndCorners) {
  const Box workspace{Vec3(-0.2, -0.15, -0.1), Vec3(0.2, 0.15, 0.1)};
  const double resolution = 0.02;
  std::vector<Vec3> origins = {Vec3(0.001, 0.003, 0.002), Vec3(0.19, 0.149, -0.099),
                               Vec3(0.5, 0.0013, 0.0013), Vec3(0.21, 0.16, 0.11)};
  for (const Vec3& origin : origins) {
    std::vector<Vec3> points, far_points;
    for (const double a : {0.17, -0.23, 0.301, -0.417, 0.6}) {
      for (const double b : {0.0, 0.11, -0.29}) {
        points.push_back(origin + Vec3(a, a, b));
        points.push_back(origin + Vec3(a, b, a));
        points.push_back(origin + Vec3(b, a, -a));
        far_points.push_back(origin + 9 * Vec3(a, -a, b));
        far_points.push_back(origin + 9 * Vec3(b, 0, a));
      }
      points.push_back(origin + Vec3(a, a, a));
      far_points.push_back(origin + 9 * Vec3(a, -a, a));
    }
    // Along the box's faces and edges, and just outside the ring.
    for (const double y : {-0.15, 0.15, 0.17, 0.19}) {
      points.push_back(Vec3(-0.2, y, 0.1));
      far_points.push_back(Vec3(-5, y, 0.1 + (origin.z() - 0.1) * 0.0));
    }
    SCOPED_TRACE("origin " + std::to_string(origin.x()));
    bool covered = false;
    EXPECT_GT(ExpectClippedEqualsInsertPointCloud(workspace, resolution, origin, points, far_points,
                                                  1.5, &covered),
              50u);
    // Only from outside the box and two voxels away from it.
    EXPECT_EQ(covered, origin.x() == 0.5);
  }
}

// Random origins inside, on and outside the box and random rays: the property test of the clip.
TEST(ClippedIntegration, RandomScansGiveTheSameMapInsideTheBox) {
  std::mt19937_64 random(20261215);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Box workspace{Vec3(-0.3, -0.2, -0.25), Vec3(0.25, 0.3, 0.2)};
  for (int scene = 0; scene < 8; ++scene) {
    const double scale = scene % 3 == 0 ? 0.25 : 1.2;  // inside the box, or around it
    const Vec3 origin(scale * unit(random), scale * unit(random), scale * unit(random));
    std::vector<Vec3> points, far_points;
    for (int i = 0; i < 1500; ++i) {
      const Vec3 target(0.5 * unit(random), 0.5 * unit(random), 0.5 * unit(random));
      const Vec3 direction = (target - origin).normalized();
      const double reach = 2.0 * (1.0 + unit(random));
      (i % 4 == 0 ? far_points : points).push_back(origin + (i % 4 == 0 ? 6.0 : reach) * direction);
    }
    SCOPED_TRACE("scene " + std::to_string(scene));
    bool covered = false;
    ExpectClippedEqualsInsertPointCloud(workspace, 0.015, origin, points, far_points, 1.8,
                                        &covered);
  }
}

TEST(ScanValidation, DirectionsAreUnitWithinOneThousandthAndTheFirstBadOneIsNamed) {
  const PartialModel model = test::MakeModel(0.02, Box{Vec3::Constant(-0.3), Vec3::Constant(0.3)});
  const Vec3 origin(1, 0, 0);
  const auto check = [&](const Vec3& direction) {
    std::vector<Vec3> misses(1000, Vec3(-1, 0, 0));
    misses[617] = direction;
    return model.ValidateScan({}, misses, origin, 3);
  };
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  // Inside the tolerance, up to its edges (by the norm itself, as the check is stated).
  for (const double norm : {1.0, 0.9995, 1.0005, 0.999 + 1e-9, 1.001 - 1e-9}) {
    EXPECT_TRUE(check(Vec3(0, -norm, 0)).ok()) << norm;
    EXPECT_TRUE(check(Vec3(-norm, norm, norm).normalized() * norm).ok()) << norm;
  }
  // At the last doubles either side of each edge (norms exact for an axis vector), past the
  // squared norms' band, where the norm itself decides.
  EXPECT_TRUE(check(Vec3(0, 0, 1.001)).ok());
  EXPECT_TRUE(check(Vec3(0, 0, -0.9990000000000001)).ok());
  for (const Vec3& bad :
       {Vec3(0, -(0.999 - 1e-9), 0), Vec3(0, 0, 1.001 + 1e-9), Vec3(0, 0, 1.0010000000000001),
        Vec3(0, 0, 0.999), Vec3(0, 0, 0), Vec3(0, 2, 0), Vec3(1e200, 0, 0), Vec3(0, 1e-200, 0),
        Vec3(nan, 0, 1), Vec3(0, inf, 0), Vec3(-inf, 0, 0)}) {
    const Status status = check(bad);
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument) << bad.transpose();
    EXPECT_NE(status.message().find("miss_directions[617]"), std::string::npos) << status.message();
  }
}

TEST(ScanValidation, PointsMustBeFiniteAndWithinTheMapsRange) {
  const PartialModel model = test::MakeModel(0.02, Box{Vec3::Constant(-0.3), Vec3::Constant(0.3)});
  const auto check = [&](const Vec3& point) {
    std::vector<Vec3> points(1000, Vec3(0.1, 0.1, 0.1));
    points[401] = point;
    return model.ValidateScan(points, {}, Vec3(1, 0, 0), 3);
  };
  EXPECT_TRUE(check(Vec3(-0.2, 0.25, 100)).ok());
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(check(Vec3(nan, 0, 0)).message().find("points[401] is not finite"), std::string::npos);
  EXPECT_NE(check(Vec3(0, -inf, 0)).message().find("points[401] is not finite"), std::string::npos);
  EXPECT_NE(check(Vec3(0, 0, 1e9)).message().find("points[401] lies outside the map's range"),
            std::string::npos);
  // The range's edge itself is outside; the last double before it inside.
  const double limit = internal::AddressableHalfRange(0.02);
  EXPECT_FALSE(check(Vec3(0, -limit, 0)).ok());
  EXPECT_FALSE(check(Vec3(limit, 0, 0)).ok());
  EXPECT_TRUE(check(Vec3(0, 0, std::nextafter(limit, 0.0))).ok());
}

TEST(ClippedIntegration, MissesNeedAFiniteRangeAndUnitDirections) {
  PartialModel model = test::MakeModel(0.02, Box{Vec3::Constant(-0.3), Vec3::Constant(0.3)});
  const Vec3 origin(1, 0, 0);
  EXPECT_EQ(model.Integrate({}, {Vec3(-1, 0, 0)}, origin, -1).status().code(),
            StatusCode::kInvalidArgument);
  const Status status = model.Integrate({}, {Vec3(-1, 0, 0), Vec3(-2, 0, 0)}, origin, 3).status();
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("miss_directions[1]"), std::string::npos);
  EXPECT_FALSE(model.HasMeasurements());  // nothing was written
  // A miss clears the voxels it passes in the workspace (p = prob_miss = 0.4), nothing outside.
  ASSERT_TRUE(model.Integrate({}, {Vec3(-1, 0, 0)}, origin, 3).ok());
  EXPECT_NEAR(model.Probability(*model.KeyOf(Vec3(0.1, 0, 0))), 0.4, 1e-6);
  EXPECT_EQ(model.Classify(*model.KeyOf(Vec3(-0.29, 0, 0))), VoxelClass::kFree);
  EXPECT_FALSE(model.IsMeasured(*model.KeyOf(Vec3(0.7, 0, 0))));
  EXPECT_FALSE(model.IsMeasured(*model.KeyOf(Vec3(-0.7, 0, 0))));
}

}  // namespace
}  // namespace vantage
