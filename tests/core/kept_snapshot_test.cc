// The snapshot a model keeps (PartialModel::KeepSnapshot): updated by each scan, voxel by voxel,
// it must equal the tree everywhere after every kind of scan, and a snapshot taken before a scan
// must not change under its reader.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "scenes.h"
#include "vantage/planner.h"
#include "vantage/registry.h"
#include "vantage/robot.h"
#include "vantage/thread_pool.h"
#include "vantage/workspace_grid.h"

namespace vantage {
namespace {

const Box kWorkspace{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3)};

// Every cell of the grid, ring included, against a tree search: log-odds, class and the fast
// engine's class byte (the ring marked).
void ExpectGridIsTheTree(const WorkspaceGrid& grid, const PartialModel& model) {
  for (std::uint32_t index = 0; index < grid.size(); ++index) {
    const VoxelKey key = grid.KeyAt(index);
    ASSERT_EQ(grid.LogOdds(index), model.LogOdds(key)) << index;
    ASSERT_EQ(grid.Class(index), model.Classify(key)) << index;
    const std::uint8_t walk_class =
        grid.InWorkspace(index) ? std::uint8_t(model.Classify(key)) : kRingWalkClass;
    ASSERT_EQ(grid.WalkClassData()[index], walk_class) << index;
  }
  for (std::uint32_t tail = 0; tail < 8; ++tail) {
    ASSERT_EQ(grid.WalkClassData()[grid.size() + tail], kRingWalkClass);
  }
}

// The model's stats (from the kept cells' block counts) against a count from scratch: fresh cells
// made from the tree, and, with `by_tree`, a tree search per voxel and neighbour.
void ExpectStatsAreCountedAfresh(const PartialModel& model, bool by_tree = false) {
  const ModelStats stats = model.Stats();
  const WorkspaceCells::ClassCounts fresh = WorkspaceCells(model).Counts();
  EXPECT_EQ(stats.occupied, fresh.occupied);
  EXPECT_EQ(stats.free, fresh.free);
  EXPECT_EQ(stats.unknown, fresh.unknown);
  EXPECT_EQ(stats.visible_unknown, fresh.visible_unknown);
  EXPECT_EQ(stats.frontier_unknown, fresh.frontier_unknown);
  EXPECT_EQ(stats.occupied + stats.free + stats.unknown, stats.workspace_voxels);
  if (!by_tree) return;
  std::uint64_t occupied = 0, visible = 0, frontier = 0;
  const KeyBox& box = model.workspace_keys();
  for (int z = box.min[2]; z <= box.max[2]; ++z) {
    for (int y = box.min[1]; y <= box.max[1]; ++y) {
      for (int x = box.min[0]; x <= box.max[0]; ++x) {
        const VoxelKey key{std::uint16_t(x), std::uint16_t(y), std::uint16_t(z)};
        occupied += model.Classify(key) == VoxelClass::kOccupied ? 1 : 0;
        visible += model.IsVisibleUnknown(key) ? 1 : 0;
        frontier += model.IsFrontierUnknown(key) ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(stats.occupied, occupied);
  EXPECT_EQ(stats.visible_unknown, visible);
  EXPECT_EQ(stats.frontier_unknown, frontier);
}

std::vector<float> LogOddsOf(const WorkspaceGrid& grid) {
  std::vector<float> values(grid.size());
  for (std::uint32_t index = 0; index < grid.size(); ++index) values[index] = grid.LogOdds(index);
  return values;
}

// The directions of a sensor's rays from `pose` that miss the sphere: rays without a return.
std::vector<Vec3> MissesOf(const Sensor& sensor, const Pose& pose, double radius) {
  std::vector<Vec3> misses;
  for (const Vec3& ray : sensor.rays()) {
    const Vec3 direction = pose.linear() * ray;
    if (!test::RaySphere(pose.translation(), direction, Vec3::Zero(), radius)) {
      misses.push_back(direction);
    }
  }
  return misses;
}

// The sphere from `eye` by a small sensor.
test::WorldScan SphereFrom(const Vec3& eye) {
  const Sensor sensor(SensorConfig{48, 36, 60, 45, 0.05, 2.0});
  return test::ScanSphere(sensor, LookAt(eye, Vec3::Zero()), Vec3::Zero(), 0.15);
}

// A 2 cm model of the workspace that keeps its snapshot, after one scan of the sphere from +x.
PartialModel KeptModelAfterAScan() {
  PartialModel model = test::MakeModel(0.02, kWorkspace);
  model.KeepSnapshot();
  const test::WorldScan scan = SphereFrom(Vec3(0.9, 0, 0.2));
  EXPECT_TRUE(model.Integrate(scan.points, scan.origin, 2.0).ok());
  return model;
}

class KeptSnapshot : public ::testing::TestWithParam<SurfaceUpdate> {};

TEST_P(KeptSnapshot, EqualsTheTreeAfterEveryKindOfScan) {
  PartialModel model = test::MakeModel(0.02, kWorkspace, GetParam());
  model.KeepSnapshot();
  ASSERT_TRUE(model.KeepsSnapshot());
  ExpectGridIsTheTree(WorkspaceGrid(model), model);
  const Sensor sensor(SensorConfig{48, 36, 60, 45, 0.05, 2.0});
  struct Step {
    Vec3 eye;
    bool dense;
    IntegrationRegion region;
    bool misses;
  };
  // Dense and plain (OctoMap's own) paths, clipped and not, with rays without a return, and the
  // same view again so that voxels clamp.
  const Step steps[] = {{Vec3(0.9, 0, 0.2), true, IntegrationRegion::kWorkspace, false},
                        {Vec3(-0.4, 0.8, -0.1), true, IntegrationRegion::kEverywhere, true},
                        {Vec3(0, -0.7, 0.6), false, IntegrationRegion::kEverywhere, false},
                        {Vec3(0.2, 0.3, -0.9), false, IntegrationRegion::kEverywhere, true},
                        {Vec3(0.9, 0, 0.2), true, IntegrationRegion::kWorkspace, true},
                        {Vec3(0.9, 0, 0.2), true, IntegrationRegion::kWorkspace, true},
                        {Vec3(0.9, 0, 0.2), true, IntegrationRegion::kWorkspace, true}};
  for (const Step& step : steps) {
    const Pose pose = LookAt(step.eye, Vec3::Zero());
    const test::WorldScan scan = test::ScanSphere(sensor, pose, Vec3::Zero(), 0.15);
    IntegrationOptions options;
    options.dense = step.dense;
    options.region = step.region;
    const std::vector<Vec3> misses =
        step.misses ? MissesOf(sensor, pose, 0.15) : std::vector<Vec3>{};
    ASSERT_TRUE(model.Integrate(scan.points, misses, scan.origin, 2.0, options).ok());
    ExpectGridIsTheTree(WorkspaceGrid(model), model);
    ExpectStatsAreCountedAfresh(model);
  }
  // Set by hand, in the workspace and in its ring.
  ASSERT_TRUE(model.SetProbability(test::KeyAt(model, Vec3(0.01, 0.01, 0.01)), 0.9).ok());
  ASSERT_TRUE(model.SetProbability(test::KeyAt(model, Vec3(0.31, 0.01, 0.01)), 0.2).ok());
  ExpectGridIsTheTree(WorkspaceGrid(model), model);
  ExpectStatsAreCountedAfresh(model, /*by_tree=*/true);
  const ModelStats stats = model.Stats();
  EXPECT_GT(stats.occupied, 100u);
  EXPECT_GT(stats.free, 1000u);
}

TEST(KeptSnapshotCounts, FollowEachScanBlockByBlock) {
  // 1 cm: 60 voxels a side, 4 blocks of 16 (the last one short) on each axis.
  PartialModel model = test::MakeModel(0.01, kWorkspace);
  model.KeepSnapshot();
  ExpectStatsAreCountedAfresh(model);
  const Sensor sensor(SensorConfig{64, 48, 60, 45, 0.05, 2.0});
  for (const Vec3& eye :
       {Vec3(0.9, 0, 0.2), Vec3(-0.4, 0.8, -0.1), Vec3(0, -0.7, 0.6), Vec3(0.2, 0.3, -0.9)}) {
    const test::WorldScan scan =
        test::ScanSphere(sensor, LookAt(eye, Vec3::Zero()), Vec3::Zero(), 0.15);
    ASSERT_TRUE(model.Integrate(scan.points, scan.origin, 2.0).ok());
    ExpectStatsAreCountedAfresh(model);
  }
  // Single voxels on block faces, edges and corners, and in the ring, each counted once.
  for (const Vec3& point :
       {Vec3(-0.295, -0.295, -0.295), Vec3(-0.135, 0.025, -0.135), Vec3(-0.145, -0.145, -0.145),
        Vec3(0.305, 0.0, 0.0), Vec3(0.175, 0.175, 0.295)}) {
    ASSERT_TRUE(model.SetProbability(test::KeyAt(model, point), 0.97).ok());
    ExpectStatsAreCountedAfresh(model);
    ASSERT_TRUE(model.SetProbability(test::KeyAt(model, point), 0.12).ok());
    ExpectStatsAreCountedAfresh(model);
  }
  ExpectStatsAreCountedAfresh(model, /*by_tree=*/true);
}

INSTANTIATE_TEST_SUITE_P(BothSurfaceRules, KeptSnapshot,
                         ::testing::Values(SurfaceUpdate::kKeep, SurfaceUpdate::kOctomap));

TEST(KeptSnapshotCounts, ASnapshotFirstKeptAfterScansCountsWhatTheyMeasured) {
  // Cells made from a tree count only the blocks its leaves come near: the rest must be unknown.
  PartialModel model = test::MakeModel(0.02, kWorkspace);
  const test::WorldScan scan = SphereFrom(Vec3(0.9, 0, 0.2));
  ASSERT_TRUE(model.Integrate(scan.points, scan.origin, 2.0).ok());
  ASSERT_TRUE(model.SetProbability(test::KeyAt(model, Vec3(-0.29, -0.29, -0.29)), 0.2).ok());
  model.KeepSnapshot();
  ExpectStatsAreCountedAfresh(model, /*by_tree=*/true);
  EXPECT_GT(model.Stats().frontier_unknown, 0u);
}

TEST(KeptSnapshotVersions, ASnapshotTakenBeforeAScanDoesNotChange) {
  PartialModel model = KeptModelAfterAScan();
  const WorkspaceGrid before(model);
  const std::vector<float> values = LogOddsOf(before);
  // Taken while nothing changes, a second snapshot shares the cells.
  EXPECT_EQ(LogOddsOf(WorkspaceGrid(model)), values);

  const test::WorldScan second = SphereFrom(Vec3(-0.9, 0, -0.2));
  ASSERT_TRUE(model.Integrate(second.points, second.origin, 2.0).ok());
  EXPECT_EQ(LogOddsOf(before), values);  // the reader's version
  const WorkspaceGrid after(model);
  ExpectGridIsTheTree(after, model);
  std::size_t changed = 0;
  for (std::uint32_t index = 0; index < after.size(); ++index) {
    changed += after.LogOdds(index) != values[index] ? 1 : 0;
  }
  EXPECT_GT(changed, 500u);

  // A copy of the model shares the cells; a scan into the copy leaves the original's alone.
  PartialModel copy = model;
  const std::vector<float> original = LogOddsOf(after);
  const test::WorldScan first = SphereFrom(Vec3(0.9, 0, 0.2));
  ASSERT_TRUE(copy.Integrate(first.points, first.origin, 2.0).ok());
  ExpectGridIsTheTree(WorkspaceGrid(copy), copy);
  EXPECT_EQ(LogOddsOf(WorkspaceGrid(model)), original);
}

TEST(KeptSnapshotVersions, AScanThatIsRefusedLeavesTheCellsAsTheyWere) {
  PartialModel model = KeptModelAfterAScan();
  const test::WorldScan scan = SphereFrom(Vec3(0.9, 0, 0.2));
  const std::vector<float> values = LogOddsOf(WorkspaceGrid(model));
  std::vector<Vec3> bad = scan.points;
  bad.push_back(Vec3(std::nan(""), 0, 0));
  EXPECT_FALSE(model.Integrate(bad, scan.origin, 2.0).ok());
  EXPECT_EQ(LogOddsOf(WorkspaceGrid(model)), values);
  ExpectGridIsTheTree(WorkspaceGrid(model), model);
}

TEST(KeptSnapshotPlans, APlanOnTheKeptSnapshotIsThePlanOnAFreshOne) {
  PartialModel kept = test::MakeModel(0.02, kWorkspace);
  kept.KeepSnapshot();
  PartialModel fresh = test::MakeModel(0.02, kWorkspace);
  const Sensor sensor(SensorConfig{48, 36, 60, 45, 0.05, 2.0});
  for (const Vec3& eye : {Vec3(0.9, 0, 0.2), Vec3(-0.4, 0.8, -0.1)}) {
    const test::WorldScan scan =
        test::ScanSphere(sensor, LookAt(eye, Vec3::Zero()), Vec3::Zero(), 0.15);
    ASSERT_TRUE(kept.Integrate(scan.points, scan.origin, 2.0).ok());
    ASSERT_TRUE(fresh.Integrate(scan.points, scan.origin, 2.0).ok());
  }
  ASSERT_FALSE(fresh.KeepsSnapshot());
  const FreeFlyer robot;
  ThreadPool pool(2);
  Planner planner(pool);
  PlanRequest request;
  request.metric = "fig";
  request.synthesis = "view_sphere";
  request.synthesis_params = {{"count", "32"}, {"radius", "0.9"}};
  request.top_k = 32;
  const PlanResult on_fresh = planner.Plan(fresh, sensor, robot, request).value();
  const PlanResult on_kept = planner.Plan(kept, sensor, robot, request).value();
  ASSERT_EQ(on_kept.views.size(), on_fresh.views.size());
  ASSERT_GT(on_kept.views.size(), 10u);
  for (std::size_t i = 0; i < on_kept.views.size(); ++i) {
    EXPECT_EQ(on_kept.views[i].candidate_index, on_fresh.views[i].candidate_index) << i;
    EXPECT_EQ(on_kept.views[i].score, on_fresh.views[i].score) << i;
  }
  EXPECT_EQ(kept.Stats().unknown, fresh.Stats().unknown);
  // The cells, and a palette of a few dozen values.
  EXPECT_GE(kept.KeptSnapshotBytes(), PartialModel::SnapshotBytesFor(kept.config()));
  EXPECT_LT(kept.KeptSnapshotBytes(), PartialModel::SnapshotBytesFor(kept.config()) + 4096);
  EXPECT_EQ(fresh.KeptSnapshotBytes(), 0u);
}

// A plan releases the model before it scores; a scan made then (here from the callback itself,
// on the planning thread, where a server lets a waiting scan go) copies the cells the plan holds,
// and the plan answers for the model as it was when it began.
TEST(KeptSnapshotPlans, AScanOnceThePlanReleasedTheModelLeavesThePlanAsItWas) {
  PartialModel model = KeptModelAfterAScan();
  const Sensor sensor(SensorConfig{48, 36, 60, 45, 0.05, 2.0});
  const FreeFlyer robot;
  ThreadPool pool(2);
  Planner planner(pool);
  PlanRequest request;
  request.metric = "fig";
  request.synthesis_params = {{"count", "32"}, {"radius", "0.9"}};
  request.top_k = 32;
  const PlanResult before = planner.Plan(model, sensor, robot, request).value();
  const PartialModel untouched = model;

  int released = 0;
  std::uint64_t copy_bytes = 0;
  request.model_released = [&] {
    ++released;
    copy_bytes = model.SnapshotCopyBytes();  // the plan holds the cells
    const test::WorldScan scan = SphereFrom(Vec3(-0.9, 0.1, -0.2));
    ASSERT_TRUE(model.Integrate(scan.points, scan.origin, 2.0).ok());
  };
  const PlanResult during = planner.Plan(model, sensor, robot, request).value();
  EXPECT_EQ(released, 1);
  EXPECT_GE(copy_bytes, PartialModel::SnapshotBytesFor(model.config()));
  EXPECT_EQ(model.SnapshotCopyBytes(), 0u);  // the plan let go of them
  ASSERT_EQ(during.views.size(), before.views.size());
  ASSERT_GT(during.views.size(), 10u);
  for (std::size_t i = 0; i < during.views.size(); ++i) {
    EXPECT_EQ(during.views[i].candidate_index, before.views[i].candidate_index) << i;
    EXPECT_EQ(during.views[i].score, before.views[i].score) << i;
  }
  // The scan went in: the next plan sees it.
  EXPECT_LT(model.Stats().unknown, untouched.Stats().unknown);
  ExpectGridIsTheTree(WorkspaceGrid(model), model);
  request.model_released = nullptr;
  const PlanResult after = planner.Plan(model, sensor, robot, request).value();
  double before_best = 0, after_best = 0;
  for (const ScoredView& view : before.views) before_best = std::max(before_best, view.score);
  for (const ScoredView& view : after.views) after_best = std::max(after_best, view.score);
  EXPECT_LT(after_best, before_best);

  // The reference engine reads the tree to the end: it never releases the model.
  released = 0;
  request.engine = EngineKind::kReference;
  request.model_released = [&] { ++released; };
  ASSERT_TRUE(planner.Plan(model, sensor, robot, request).ok());
  EXPECT_EQ(released, 0);
}

TEST(KeptSnapshotPlans, AScanOnceAnEvaluationReleasedTheModelLeavesItsScoresAsTheyWere) {
  PartialModel model = KeptModelAfterAScan();
  const Sensor sensor(SensorConfig{48, 36, 60, 45, 0.05, 2.0});
  const FreeFlyer robot;
  ThreadPool pool(2);
  Planner planner(pool);
  std::vector<Pose> poses;
  for (const Vec3& direction : FibonacciDirections(24)) {
    poses.push_back(LookAt(0.9 * direction, Vec3::Zero()));
  }
  const Planner::Evaluation before =
      planner.Evaluate(model, sensor, robot, poses, "vuv", {}, EngineKind::kFast).value();
  const PartialModel untouched = model;
  int released = 0;
  const auto scan_on_release = [&] {
    ++released;
    EXPECT_GT(model.SnapshotCopyBytes(), 0u);  // the evaluation holds the cells
    const test::WorldScan scan = SphereFrom(Vec3(-0.9, 0.1, -0.2));
    ASSERT_TRUE(model.Integrate(scan.points, scan.origin, 2.0).ok());
  };
  const Planner::Evaluation during =
      planner
          .Evaluate(model, sensor, robot, poses, "vuv", {}, EngineKind::kFast, {}, scan_on_release)
          .value();
  EXPECT_EQ(released, 1);
  ASSERT_EQ(during.views.size(), poses.size());
  double total = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(during.views[i].score, before.views[i].score) << i;
    total += before.views[i].score;
  }
  EXPECT_GT(total, 0);
  // The scan went in: the next evaluation sees it.
  EXPECT_LT(model.Stats().unknown, untouched.Stats().unknown);
  const Planner::Evaluation after =
      planner.Evaluate(model, sensor, robot, poses, "vuv", {}, EngineKind::kFast).value();
  double after_total = 0;
  for (const ScoredView& view : after.views) after_total += view.score;
  EXPECT_LT(after_total, total);
  // The reference engine never releases the model.
  released = 0;
  ASSERT_TRUE(planner
                  .Evaluate(model, sensor, robot, poses, "vuv", {}, EngineKind::kReference, {},
                            [&] { ++released; })
                  .ok());
  EXPECT_EQ(released, 0);
}

}  // namespace
}  // namespace vantage
