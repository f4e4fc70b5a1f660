#include "vantage/partial_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <octomap/octomap_utils.h>

#include <sstream>

#include "scenes.h"
#include "vantage/workspace_grid.h"

namespace vantage {
namespace {

using test::KeyAt;
using test::MakeModel;
using ::testing::HasSubstr;

// A corridor along +x at 0.1 m resolution; voxel centres at 0.05 + 0.1 k.
PartialModel Corridor() { return MakeModel(0.1, Box{Vec3(-0.5, -0.5, -0.5), Vec3(2.5, 0.5, 0.5)}); }

Vec3 OnAxis(double x) { return Vec3(x, 0.05, 0.05); }

TEST(PartialModelConfig, DefaultsAreValid) { EXPECT_TRUE(ValidateModelConfig({}).ok()); }

TEST(PartialModelConfig, EachBadFieldIsNamed) {
  const auto expect_rejected = [](PartialModelConfig config, const std::string& field) {
    const Status status = ValidateModelConfig(config);
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument) << field;
    EXPECT_THAT(status.message(), HasSubstr(field));
    EXPECT_FALSE(PartialModel::Create(config).ok());
  };
  PartialModelConfig config;
  config.resolution = 0;
  expect_rejected(config, "model.resolution");
  config.resolution = -0.1;
  expect_rejected(config, "model.resolution");
  config.resolution = std::nan("");
  expect_rejected(config, "model.resolution");
  config = {};
  config.workspace.min.x() = 1.0;
  expect_rejected(config, "model.workspace.min.x");
  config = {};
  config.workspace.max.y() = std::numeric_limits<double>::infinity();
  expect_rejected(config, "model.workspace.max");
  config = {};
  config.prob_hit = 0.4;
  expect_rejected(config, "model.prob_hit");
  config = {};
  config.prob_miss = 0.6;
  expect_rejected(config, "model.prob_miss");
  config = {};
  config.clamp_max = 1.0;
  expect_rejected(config, "model.clamp_max");
  config = {};
  config.band.unknown_min = 0.6;
  expect_rejected(config, "model.unknown_min");
  config = {};
  config.workspace = Box{Vec3(-100, -100, -100), Vec3(100, 100, 100)};
  expect_rejected(config, "model.workspace");
  // 1700^3 voxels: past what the snapshot's 32-bit index holds.
  config = {};
  config.resolution = 0.01;
  config.workspace = Box{Vec3(-8.5, -8.5, -8.5), Vec3(8.5, 8.5, 8.5)};
  expect_rejected(config, "model.workspace");
}

TEST(PartialModelConfig, WorkspacesPast256CubedAreValidUpToTheSnapshotsIndex) {
  // A 5 m object at 1 cm (500^3), and 1600^3: the memory budgets, not the configuration, decide.
  PartialModelConfig config;
  config.resolution = 0.01;
  config.workspace = Box{Vec3(-2.5, -2.5, -2.5), Vec3(2.5, 2.5, 2.5)};
  EXPECT_TRUE(ValidateModelConfig(config).ok());
  EXPECT_EQ(PartialModel::SnapshotBytesFor(config), 502ull * 502 * 502 * 6 + 8);
  config.workspace = Box{Vec3(-8, -8, -8), Vec3(8, 8, 8)};
  EXPECT_TRUE(ValidateModelConfig(config).ok());
}

TEST(PartialModelConfig, TheSnapshotsKeysAreTheTreesWhereverTheBoxLies) {
  // SnapshotBytesFor finds the workspace's keys without a tree: they must be the tree's.
  for (const double resolution : {0.1, 0.02, 0.013, 0.0075}) {
    for (const Box& box : {Box{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3)},
                           Box{Vec3(0.011, -1.37, 2.5), Vec3(0.47, -0.2, 2.93)},
                           Box{Vec3(-3.001, 0.0, -0.999), Vec3(-2.0, 0.25, 1.0)}}) {
      PartialModelConfig config;
      config.resolution = resolution;
      config.workspace = box;
      const PartialModel model = PartialModel::Create(config).value();
      const KeyBox& keys = model.workspace_keys();
      std::uint64_t cells = 1;
      for (int axis = 0; axis < 3; ++axis)
        cells *= std::uint64_t(keys.max[axis] - keys.min[axis]) + 3;
      EXPECT_EQ(PartialModel::SnapshotBytesFor(config), 6 * cells + 8) << resolution;
    }
  }
}

TEST(PartialModel, UnmeasuredVoxelsInTheBoxAreUnknownAtOneHalf) {
  const PartialModel model = Corridor();
  const VoxelKey key = KeyAt(model, OnAxis(0.35));
  EXPECT_FALSE(model.IsMeasured(key));
  EXPECT_DOUBLE_EQ(model.Probability(key), 0.5);
  EXPECT_EQ(model.Classify(key), VoxelClass::kUnknown);
  EXPECT_TRUE(model.InWorkspace(key));
  EXPECT_FALSE(model.InWorkspace(KeyAt(model, OnAxis(3.05))));
  EXPECT_FALSE(model.HasMeasurements());
}

TEST(PartialModel, ScanOfAWallMarksTheRayFreeAndTheEndOccupied) {
  PartialModel model = Corridor();
  const IntegrationStats stats = model.Integrate({OnAxis(1.05)}, OnAxis(0.05), -1).value();
  EXPECT_EQ(stats.points, 1u);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(model.Classify(KeyAt(model, OnAxis(0.05 + 0.1 * k))), VoxelClass::kFree) << k;
    EXPECT_NEAR(model.Probability(KeyAt(model, OnAxis(0.05 + 0.1 * k))), 0.4, 1e-6);
  }
  EXPECT_EQ(model.Classify(KeyAt(model, OnAxis(1.05))), VoxelClass::kOccupied);
  EXPECT_NEAR(model.Probability(KeyAt(model, OnAxis(1.05))), 0.7, 1e-6);
  EXPECT_FALSE(model.IsMeasured(KeyAt(model, OnAxis(1.15))));
  EXPECT_EQ(model.scans_integrated(), 1u);
  EXPECT_TRUE(model.HasMeasurements());
}

TEST(PartialModel, AScanThatMissesTheWorkspaceIsCountedAndWarnedOf) {
  PartialModel model = Corridor();  // y and z in [-0.5, 0.5]
  // A wall 1 m ahead of a sensor 3 m beside the corridor, and a miss pointing away from it.
  const Vec3 beside(0.05, 3.05, 0.05);
  IntegrationStats stats =
      model.Integrate({beside + Vec3(1, 0, 0)}, {Vec3(0, 1, 0)}, beside, 2.0).value();
  EXPECT_EQ(stats.points_in_workspace, 0u);
  EXPECT_EQ(stats.rays_in_workspace, 0u);
  ASSERT_EQ(stats.warnings.size(), 1u);
  EXPECT_EQ(stats.warnings[0].code, ScanWarningCode::kNoWorkspaceVoxel);
  EXPECT_THAT(stats.warnings[0].message,
              HasSubstr("no point or ray of the scan reached the workspace box (-0.5, -0.5, "
                        "-0.5) to (2.5, 0.5, 0.5) m: check the sensor pose"));
  EXPECT_EQ(model.scans_integrated(), 1u);
  EXPECT_FALSE(model.WorkspaceReached());

  // A ray that only crosses the box (its end beyond it) reaches it; a point inside counts too.
  stats = model.Integrate({Vec3(0.05, -3.05, 0.05), OnAxis(1.05)}, beside, -1).value();
  EXPECT_EQ(stats.rays_in_workspace, 2u);
  EXPECT_EQ(stats.points_in_workspace, 1u);
  EXPECT_TRUE(stats.warnings.empty());
  EXPECT_TRUE(model.WorkspaceReached());
  // A copy, and a model restored with its scan count, keep it.
  EXPECT_TRUE(PartialModel(model).WorkspaceReached());
  PartialModel restored = Corridor();
  restored.set_scans_integrated(5);
  EXPECT_TRUE(restored.WorkspaceReached());
}

TEST(PartialModel, EndPointsBeyondMaxRangeOnlyClearFreeSpace) {
  PartialModel model = Corridor();
  const IntegrationStats stats = model.Integrate({OnAxis(1.05)}, OnAxis(0.05), 0.5).value();
  EXPECT_EQ(stats.points_beyond_range, 1u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(model.Classify(KeyAt(model, OnAxis(0.05 + 0.1 * k))), VoxelClass::kFree) << k;
  }
  EXPECT_FALSE(model.IsMeasured(KeyAt(model, OnAxis(0.75))));
  EXPECT_FALSE(model.IsMeasured(KeyAt(model, OnAxis(1.05))));
}

TEST(PartialModel, OccupiedWinsOverFreeWithinOneScan) {
  PartialModel model = Corridor();
  // The second ray passes through the first end point's voxel.
  (void)model.Integrate({OnAxis(1.05), OnAxis(2.05)}, OnAxis(0.05), -1).value();
  EXPECT_EQ(model.Classify(KeyAt(model, OnAxis(1.05))), VoxelClass::kOccupied);
  EXPECT_EQ(model.Classify(KeyAt(model, OnAxis(1.55))), VoxelClass::kFree);
  EXPECT_EQ(model.Classify(KeyAt(model, OnAxis(2.05))), VoxelClass::kOccupied);
}

TEST(PartialModel, RepeatedHitsClampAtTheConfiguredMaximum) {
  PartialModel model = Corridor();
  for (int i = 0; i < 40; ++i) (void)model.Integrate({OnAxis(1.05)}, OnAxis(0.05), -1).value();
  EXPECT_NEAR(model.Probability(KeyAt(model, OnAxis(1.05))), 0.971, 1e-4);
  EXPECT_NEAR(model.Probability(KeyAt(model, OnAxis(0.55))), 0.1192, 1e-4);
}

TEST(PartialModel, BadScansAreRejectedAndLeaveTheModelUnchanged) {
  PartialModel model = Corridor();
  (void)model.Integrate({OnAxis(1.05)}, OnAxis(0.05), -1).value();
  const ModelStats before = model.Stats();
  const double nan = std::nan("");

  Status status = model.Integrate({OnAxis(1.05), Vec3(nan, 0, 0)}, OnAxis(0.05), -1).status();
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("points[1]"));
  status = model.Integrate({OnAxis(1.05)}, Vec3(0, nan, 0), -1).status();
  EXPECT_THAT(status.message(), HasSubstr("sensor_origin"));
  status = model.Integrate({Vec3(1e9, 0, 0)}, OnAxis(0.05), -1).status();
  EXPECT_THAT(status.message(), HasSubstr("points[0]"));
  status = model.Integrate({OnAxis(1.05)}, OnAxis(0.05), nan).status();
  EXPECT_THAT(status.message(), HasSubstr("max_range"));

  const ModelStats after = model.Stats();
  EXPECT_EQ(after.tree_nodes, before.tree_nodes);
  EXPECT_EQ(after.occupied, before.occupied);
  EXPECT_EQ(after.free, before.free);
  EXPECT_EQ(after.scans, before.scans);
}

// Hand-built 1 m voxels: free F at (0,0,0), occupied O at (2,0,0); unknown U at (1,0,0) touches
// both, V at (0,1,0) touches F only, W at (1,1,0) touches neither (only diagonally).
class DerivedClasses : public ::testing::Test {
 protected:
  DerivedClasses() : model_(MakeModel(1.0, Box{Vec3(-3, -3, -3), Vec3(3, 3, 3)})) {
    EXPECT_TRUE(model_.SetProbability(Key(0, 0, 0), 0.2).ok());
    EXPECT_TRUE(model_.SetProbability(Key(2, 0, 0), 0.9).ok());
  }
  VoxelKey Key(int x, int y, int z) const { return KeyAt(model_, Vec3(x + 0.5, y + 0.5, z + 0.5)); }

  PartialModel model_;
};

TEST_F(DerivedClasses, VisibleAndFrontierUnknownFollowFaceNeighbours) {
  EXPECT_EQ(model_.Classify(Key(0, 0, 0)), VoxelClass::kFree);
  EXPECT_EQ(model_.Classify(Key(2, 0, 0)), VoxelClass::kOccupied);
  EXPECT_TRUE(model_.IsVisibleUnknown(Key(1, 0, 0)));
  EXPECT_TRUE(model_.IsFrontierUnknown(Key(1, 0, 0)));
  EXPECT_TRUE(model_.IsVisibleUnknown(Key(0, 1, 0)));
  EXPECT_FALSE(model_.IsFrontierUnknown(Key(0, 1, 0)));
  EXPECT_FALSE(model_.IsVisibleUnknown(Key(1, 1, 0)));
  EXPECT_FALSE(model_.IsVisibleUnknown(Key(0, 0, 0)));   // free itself
  EXPECT_FALSE(model_.IsFrontierUnknown(Key(3, 0, 0)));  // beside occupied, but no free face
}

TEST_F(DerivedClasses, EnumerationsMatchThePointQueries) {
  // F has 6 unknown face-neighbours; all are visible unknown; only U is also beside O.
  EXPECT_EQ(model_.VisibleUnknownVoxels().size(), 6u);
  const std::vector<VoxelKey> frontier = model_.FrontierUnknownVoxels();
  ASSERT_EQ(frontier.size(), 1u);
  EXPECT_EQ(frontier[0], Key(1, 0, 0));
  EXPECT_EQ(model_.VoxelsOfClass(VoxelClass::kOccupied).size(), 1u);
  EXPECT_EQ(model_.VoxelsOfClass(VoxelClass::kFree).size(), 1u);
  const ModelStats stats = model_.Stats();
  EXPECT_EQ(stats.workspace_voxels, 216u);
  EXPECT_EQ(stats.unknown, 214u);
  EXPECT_EQ(stats.visible_unknown, 6u);
  EXPECT_EQ(stats.frontier_unknown, 1u);
  EXPECT_GT(stats.memory_bytes, 0u);
}

TEST_F(DerivedClasses, NormalsPointTowardFreeSpace) {
  // O's only free neighbour is none; U's is F at -x; V's is F at -y.
  EXPECT_FALSE(model_.Normal(Key(2, 0, 0)).has_value());
  EXPECT_TRUE(model_.Normal(Key(1, 0, 0))->isApprox(Vec3(-1, 0, 0)));
  EXPECT_TRUE(model_.Normal(Key(0, 1, 0))->isApprox(Vec3(0, -1, 0)));
  EXPECT_FALSE(model_.Normal(Key(1, 1, 0)).has_value());  // not visible unknown
  // An occupied voxel with free voxels at +x and +z has a normal between them.
  ASSERT_TRUE(model_.SetProbability(Key(-2, -2, 0), 0.9).ok());
  ASSERT_TRUE(model_.SetProbability(Key(-1, -2, 0), 0.2).ok());
  ASSERT_TRUE(model_.SetProbability(Key(-2, -2, 1), 0.2).ok());
  EXPECT_TRUE(model_.Normal(Key(-2, -2, 0))->isApprox(Vec3(1, 0, 1).normalized()));
}

TEST(WorkspaceGrid, SnapshotEqualsATreeSearchPerVoxelAfterPruning) {
  PartialModel model = MakeModel(0.02, Box{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3)});
  const Sensor sensor(SensorConfig{64, 48, 60, 45, 0.05, 3.0});
  for (const Vec3& eye : {Vec3(1, 0, 0.2), Vec3(-0.5, 0.8, -0.1)}) {
    const Pose pose = LookAt(eye, Vec3::Zero());
    const test::WorldScan scan = test::ScanSphere(sensor, pose, Vec3::Zero(), 0.15);
    ASSERT_FALSE(scan.points.empty());
    ASSERT_TRUE(model.Integrate(scan.points, scan.origin, 3.0).ok());
  }
  const WorkspaceGrid grid(model);
  EXPECT_EQ(std::uint64_t(grid.dim(0) - 2) * (grid.dim(1) - 2) * (grid.dim(2) - 2),
            model.workspace_keys().VoxelCount());
  std::uint64_t measured = 0;
  for (std::uint32_t index = 0; index < grid.size(); ++index) {
    const VoxelKey key = grid.KeyAt(index);
    ASSERT_EQ(grid.Index(key), index);
    ASSERT_EQ(grid.LogOdds(index), model.LogOdds(key)) << index;
    ASSERT_EQ(grid.Class(index), model.Classify(key));
    measured += model.IsMeasured(key) ? 1 : 0;
    if (grid.InWorkspace(index)) {
      ASSERT_EQ(grid.IsVisibleUnknown(index), model.IsVisibleUnknown(key));
      ASSERT_EQ(grid.IsFrontierUnknown(index), model.IsFrontierUnknown(key));
    }
  }
  EXPECT_GT(measured, 1000u);
  const ModelStats stats = model.Stats();
  EXPECT_GT(stats.occupied, 100u);
  EXPECT_GT(stats.frontier_unknown, 0u);
}

TEST(PartialModelFiles, FullFormatRoundTripsEveryLogOdds) {
  PartialModel model = Corridor();
  (void)model.Integrate({OnAxis(1.05), Vec3(1.05, 0.35, 0.05)}, OnAxis(0.05), -1).value();
  std::stringstream file;
  ASSERT_TRUE(model.Save(file, ModelFormat::kFull).ok());
  const PartialModel loaded = PartialModel::Load(file, ModelFormat::kFull, model.config()).value();
  EXPECT_DOUBLE_EQ(loaded.resolution(), 0.1);
  const WorkspaceGrid original(model);
  for (std::uint32_t index = 0; index < original.size(); ++index) {
    ASSERT_EQ(loaded.LogOdds(original.KeyAt(index)), original.LogOdds(index));
  }
  EXPECT_TRUE(loaded.HasMeasurements());
}

TEST(PartialModelFiles, BinaryFormatKeepsTheClasses) {
  PartialModel model = Corridor();
  (void)model.Integrate({OnAxis(1.05)}, OnAxis(0.05), -1).value();
  std::stringstream file;
  ASSERT_TRUE(model.Save(file, ModelFormat::kBinary).ok());
  const PartialModel loaded =
      PartialModel::Load(file, ModelFormat::kBinary, model.config()).value();
  const WorkspaceGrid original(model);
  for (std::uint32_t index = 0; index < original.size(); ++index) {
    ASSERT_EQ(loaded.Classify(original.KeyAt(index)), original.Class(index));
  }
}

TEST(PartialModelFiles, GarbageIsRejected) {
  std::stringstream garbage("not an octree at all");
  EXPECT_EQ(PartialModel::Load(garbage, ModelFormat::kFull, {}).status().code(),
            StatusCode::kInvalidArgument);
  std::stringstream garbage2("# Octomap OcTree binary file\nnonsense\n");
  EXPECT_EQ(PartialModel::Load(garbage2, ModelFormat::kBinary, {}).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(ModelFormatFromName("ply").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ModelFormatFromName(".bt").value(), ModelFormat::kBinary);
}

TEST(PartialModelFiles, DamagedFilesAreRefusedWithoutReadingPastTheirEnd) {
  // OctoMap's readers read on past the end of damaged data (a cut .bt grew a tree without end):
  // the file is checked whole before OctoMap reads it.
  PartialModel model = Corridor();
  (void)model.Integrate({OnAxis(1.05)}, OnAxis(0.05), -1).value();
  for (const ModelFormat format : {ModelFormat::kBinary, ModelFormat::kFull}) {
    std::stringstream saved;
    ASSERT_TRUE(model.Save(saved, format).ok());
    const std::string file = saved.str();
    const std::size_t data = file.find("data\n") + 5;
    ASSERT_GT(file.size(), data + 10);
    // Cut anywhere: refused, never read on.
    for (std::size_t length = 0; length < file.size(); ++length) {
      std::istringstream cut(file.substr(0, length));
      const Status status = PartialModel::Load(cut, format, model.config()).status();
      ASSERT_EQ(status.code(), StatusCode::kInvalidArgument) << "cut at " << length;
    }
    auto refused = [&](const std::string& damaged, const std::string& expected) {
      std::istringstream in(damaged);
      const Status status = PartialModel::Load(in, format, model.config()).status();
      EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
      EXPECT_THAT(status.message(), HasSubstr(expected));
    };
    refused(file + "x", "bytes follow the end of the tree");
    std::string wrong_size = file;
    wrong_size.replace(wrong_size.find("size "), 5, "size 1");  // "size 1NNN": more nodes
    refused(wrong_size, "the header says");
    std::string bad_res = file;
    bad_res.replace(bad_res.find("res "), 4, "res -");
    refused(bad_res, "resolution must be a positive number");
    std::string other_tree = file;
    other_tree.replace(other_tree.find("id OcTree"), 9, "id ColorOcTree");
    refused(other_tree, "not an OcTree");
    // Nesting past the tree's 16 levels: every node says "one inner child".
    const std::string header = file.substr(0, file.find("size "));
    if (format == ModelFormat::kBinary) {
      // 16 levels are a tree: the depth-15 node has a leaf child; one more level is not.
      std::string deepest;
      for (int level = 0; level < 15; ++level) deepest += std::string("\x03\0", 2);
      std::istringstream sixteen(header + "size 17\nres 0.1\ndata\n" + deepest +
                                 std::string("\x01\0", 2));
      EXPECT_TRUE(PartialModel::Load(sixteen, format, model.config()).ok());
      std::string nodes;
      for (int level = 0; level < 17; ++level) nodes += std::string("\x03\0", 2);
      refused(header + "size 17\nres 0.1\ndata\n" + nodes, "16 levels");
    } else {
      std::string deepest;
      for (int level = 0; level < 16; ++level) deepest += std::string("\0\0\0\0\x01", 5);
      std::istringstream sixteen(header + "size 17\nres 0.1\ndata\n" + deepest +
                                 std::string(5, '\0'));
      EXPECT_TRUE(PartialModel::Load(sixteen, format, model.config()).ok());
      std::string nodes;
      for (int level = 0; level < 18; ++level) nodes += std::string("\0\0\0\0\x01", 5);
      refused(header + "size 18\nres 0.1\ndata\n" + nodes, "16 levels");
      // A value that is not a number.
      const float nan = std::numeric_limits<float>::quiet_NaN();
      std::string not_a_number(reinterpret_cast<const char*>(&nan), sizeof(float));
      refused(header + "size 1\nres 0.1\ndata\n" + not_a_number + std::string(1, '\0'),
              "not a finite number");
    }
  }
}

}  // namespace
}  // namespace vantage
