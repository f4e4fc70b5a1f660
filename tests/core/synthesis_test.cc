#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "scenes.h"
#include "ur5.h"
#include "vantage/planner.h"
#include "vantage/registry.h"
#include "vantage/robots.h"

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

TEST_F(SynthesisTest, AViewSphereOfRadiusZeroIsFittedToTheWorkspaceAndTheSensor) {
  // The workspace's edge (1 m) and a fifth spans the narrower field of view (45 deg)
  // 0.6 / tan(22.5 deg) away.
  const double fitted = 0.6 / std::tan(22.5 * M_PI / 180.0);
  for (const Pose& pose : Generate("view_sphere", {{"radius", "0"}, {"count", "20"}})) {
    EXPECT_NEAR((pose.translation() - centre_).norm(), fitted, 1e-9);
    EXPECT_TRUE(LooksAt(pose, centre_));
  }
  // A wider lens comes nearer; the horizontal angle counts when it is the narrower.
  SensorConfig wide;
  wide.horizontal_fov_deg = 70;
  wide.vertical_fov_deg = 90;
  sensor_ = Sensor(wide);
  for (const Pose& pose : Generate("view_sphere", {{"radius", "0"}, {"count", "5"}})) {
    EXPECT_NEAR((pose.translation() - centre_).norm(), 0.6 / std::tan(35 * M_PI / 180.0), 1e-9);
  }
  // A coarse camera comes nearer, to where its rays fall 3/4 of a voxel (5 cm) apart: 32x24 rays
  // over 58x45 deg are 1.875 deg apart vertically.
  SensorConfig coarse;
  coarse.width = 32;
  coarse.height = 24;
  sensor_ = Sensor(coarse);
  for (const Pose& pose : Generate("view_sphere", {{"radius", "0"}, {"count", "5"}})) {
    EXPECT_NEAR((pose.translation() - centre_).norm(), 0.75 * 0.05 / (1.875 * M_PI / 180.0), 1e-9);
  }
  // Never beyond the sensor's depth, nor nearer than its least depth past the workspace's half.
  SensorConfig short_range;
  short_range.max_depth = 0.8;
  sensor_ = Sensor(short_range);
  for (const Pose& pose : Generate("view_sphere", {{"radius", "0"}, {"count", "5"}})) {
    EXPECT_NEAR((pose.translation() - centre_).norm(), 0.8, 1e-9);
  }
  SensorConfig fisheye;
  fisheye.horizontal_fov_deg = 170;
  fisheye.vertical_fov_deg = 170;
  fisheye.min_depth = 0.2;
  sensor_ = Sensor(fisheye);
  for (const Pose& pose : Generate("view_sphere", {{"radius", "0"}, {"count", "5"}})) {
    EXPECT_NEAR((pose.translation() - centre_).norm(), 0.7, 1e-9);
  }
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

// An open-topped box (0.2 m, 2 cm walls) at the origin, as a view from its side leaves it: the
// walls known, the space around and above it free, its inside and the shadow behind its -x wall
// unknown. `lid_z`, when given, puts an occupied plate across the workspace at that height.
PartialModel OpenBoxSeenFromTheSide(std::optional<double> lid_z = std::nullopt) {
  PartialModel model = MakeModel(0.02, Box{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3)});
  test::FillBox(model, Box{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3)}, 0.2);
  test::FillBox(model, Box{Vec3(-0.3, -0.1, -0.1), Vec3(-0.1, 0.1, 0.1)}, 0.5);      // the shadow
  test::FillBox(model, Box{Vec3(-0.1, -0.1, -0.1), Vec3(0.1, 0.1, 0.1)}, 0.9);       // the walls
  test::FillBox(model, Box{Vec3(-0.08, -0.08, -0.08), Vec3(0.08, 0.08, 0.1)}, 0.5);  // inside
  if (lid_z)
    test::FillBox(model, Box{Vec3(-0.3, -0.3, *lid_z), Vec3(0.3, 0.3, *lid_z + 0.02)}, 0.9);
  return model;
}

bool InsideTheBox(const Vec3& point) {
  return std::abs(point.x()) < 0.08 && std::abs(point.y()) < 0.08 && point.z() > -0.08 &&
         point.z() < 0.1;
}

// Whether the segment from `from` to `to` crosses an occupied voxel of `grid`.
bool Blocked(const PartialModel& model, const WorkspaceGrid& grid, const Vec3& from,
             const Vec3& to) {
  const int steps = int((to - from).norm() / (0.25 * model.resolution())) + 1;
  for (int i = 0; i <= steps; ++i) {
    const Vec3 point = from + (to - from) * double(i) / steps;
    const std::optional<VoxelKey> key = model.KeyOf(point);
    if (!key || !model.InWorkspace(*key)) continue;
    if (grid.Class(grid.Index(*key)) == VoxelClass::kOccupied) return true;
  }
  return false;
}

// frontier_clusters' views of `model` (a free flyer, the default sensor, the centre at 0).
StatusOr<std::vector<Pose>> FrontierClusterViews(const PartialModel& model,
                                                 const ParamMap& params) {
  const WorkspaceGrid grid(model);
  const Sensor sensor(SensorConfig{});
  const FreeFlyer robot;
  const SynthesisContext context{model, grid, sensor, robot, Vec3::Zero()};
  return MakeSynthesisMethod("frontier_clusters", params).value()->Generate(context, {});
}

TEST(FrontierClusters, AViewLooksIntoAnOpenBoxThroughItsOpening) {
  const PartialModel model = OpenBoxSeenFromTheSide();
  const WorkspaceGrid grid(model);
  const std::vector<Pose> poses = FrontierClusterViews(model, {{"sphere_count", "0"}}).value();
  ASSERT_FALSE(poses.empty());
  int looking_in = 0;
  for (const Pose& pose : poses) {
    const Vec3 eye = pose.translation();
    const Vec3 axis = pose.linear().col(2);
    // Where the optical axis meets the opening's plane (z = 0.1), and a point past it.
    if (eye.z() <= 0.1 || axis.z() >= 0) continue;
    const Vec3 at_opening = eye + (0.1 - eye.z()) / axis.z() * axis;
    const Vec3 inside = eye + (0.05 - eye.z()) / axis.z() * axis;
    if (InsideTheBox(inside) && std::abs(at_opening.x()) < 0.08 &&
        std::abs(at_opening.y()) < 0.08 && !Blocked(model, grid, eye, inside)) {
      ++looking_in;
    }
  }
  // The inner rim's four sides at three stand-offs each: most of them look in.
  EXPECT_GE(looking_in, 4) << poses.size() << " views";
  // Views at the three stand-offs (0.4, 0.7 and 1.0 m) from their clusters.
  for (const Pose& pose : poses) EXPECT_GE(pose.translation().norm(), 0.3);
}

TEST(FrontierClusters, AViewSlidesBackWhenItsLineOfSightIsBlocked) {
  // A plate 0.17 m above the opening: every view above the box stands below it.
  const PartialModel model = OpenBoxSeenFromTheSide(0.26);
  const WorkspaceGrid grid(model);
  const std::vector<Pose> poses = FrontierClusterViews(model, {{"sphere_count", "0"}}).value();
  ASSERT_FALSE(poses.empty());
  int below_the_plate = 0;
  for (const Pose& pose : poses) {
    const Vec3 eye = pose.translation();
    // Its target is where the optical axis goes; nothing occupied between them.
    EXPECT_LT(eye.z(), 0.26) << eye.transpose();
    if (eye.z() > 0.1 && eye.z() < 0.26) ++below_the_plate;
    EXPECT_FALSE(Blocked(model, grid, eye, eye + 0.1 * pose.linear().col(2))) << eye.transpose();
  }
  EXPECT_GE(below_the_plate, 4);
}

TEST(FrontierClusters, AddsTheSphereAndRefusesAnEmptyRange) {
  const PartialModel model = OpenBoxSeenFromTheSide();
  const auto generate = [&](const ParamMap& params) { return FrontierClusterViews(model, params); };
  const std::size_t aimed = generate({{"sphere_count", "0"}})->size();
  EXPECT_EQ(generate({{"sphere_count", "10"}})->size(), aimed + 10);
  EXPECT_EQ(generate({{"sphere_count", "10"}, {"max_clusters", "0"}})->size(), 10u);
  const StatusOr<std::vector<Pose>> empty =
      generate({{"min_distance", "0.8"}, {"max_distance", "0.5"}});
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(empty.status().message().find("min_distance"), std::string::npos);
}

// state_space: a turntable 1 m from the centre, a UR5 on a base 0.5 m from it.
class StateSpaceTest : public ::testing::Test {
 protected:
  StateSpaceTest()
      : model_(MakeModel(0.05, Box{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3)})),
        grid_(model_),
        sensor_(SensorConfig{16, 12, 58, 45, 0.1, 3.0}) {}

  StatusOr<std::vector<View>> Generate(const Robot& robot, const ParamMap& params) {
    const SynthesisContext context{model_, grid_, sensor_, robot, Vec3::Zero()};
    StatusOr<std::unique_ptr<SynthesisMethod>> method = MakeSynthesisMethod("state_space", params);
    if (!method.ok()) return method.status();
    return (*method)->GenerateViews(context, {});
  }

  static std::shared_ptr<const Robot> Turntable(double rail_min, double rail_max) {
    RobotConfig config;
    config.kind = RobotKind::kTurntable;
    config.turntable.sensor_pose = LookAt(Vec3(1, 0, 0), Vec3::Zero());
    config.turntable.rail_min = rail_min, config.turntable.rail_max = rail_max;
    return MakeRobot(config).value();
  }

  static std::shared_ptr<const Robot> Ur5InFrontOfTheObject() {
    RobotConfig config;
    config.kind = RobotKind::kArm;
    config.arm = test::Ur5Dh(M_PI);
    config.arm.base_pose.translation() = Vec3(-0.5, 0, -0.3);
    return MakeRobot(config).value();
  }

  static double OffAxisDeg(const Pose& pose) {
    const Vec3 to_centre = (Vec3::Zero() - pose.translation()).normalized();
    return std::acos(std::clamp(pose.linear().col(2).dot(to_centre), -1.0, 1.0)) * 180 / M_PI;
  }

  PartialModel model_;
  WorkspaceGrid grid_;
  Sensor sensor_;
};

TEST_F(StateSpaceTest, ALatticeOfTableAnglesCirclesTheObject) {
  const auto table = Turntable(0, 0);
  const std::vector<View> views =
      Generate(*table, {{"sampling", "lattice"}, {"count", "8"}}).value();
  ASSERT_EQ(views.size(), 8u);
  for (std::size_t i = 0; i < views.size(); ++i) {
    // A turn has no end: 8 angles 45 degrees apart from -180, the last short of +180.
    ASSERT_EQ(views[i].state.size(), 1u);
    EXPECT_NEAR(views[i].state[0], -M_PI + double(i) * M_PI / 4, 1e-12);
    // The sensor turns the other way round the object, 1 m out, looking at it.
    const double angle = -views[i].state[0];
    EXPECT_TRUE(views[i].sensor_pose.translation().isApprox(
        Vec3(std::cos(angle), std::sin(angle), 0), 1e-12));
    EXPECT_NEAR(OffAxisDeg(views[i].sensor_pose), 0.0, 1e-6);
  }
}

TEST_F(StateSpaceTest, ALatticeWithARailTakesBothEndsOfTheRail) {
  const auto table = Turntable(-0.2, 0.4);
  // 16 = 4 x 4: 4 angles, and 4 rail heights from the bottom to the top; the rail lifts the
  // sensor off the centre line, so any angle to the centre is allowed here.
  const std::vector<View> views =
      Generate(*table, {{"sampling", "lattice"}, {"count", "17"}, {"max_off_axis_deg", "180"}})
          .value();
  ASSERT_EQ(views.size(), 16u);
  for (std::size_t i = 0; i < views.size(); ++i) {
    EXPECT_NEAR(views[i].state[0], -M_PI + double(i % 4) * M_PI / 2, 1e-12);
    EXPECT_NEAR(views[i].state[1], -0.2 + double(i / 4) * 0.2, 1e-12);
    EXPECT_NEAR(views[i].sensor_pose.translation().z(), views[i].state[1], 1e-12);
  }
  // Within 10 degrees of the axis only the heights within atan(0.176) of the centre stay: 0.
  const std::vector<View> near_axis =
      Generate(*table, {{"sampling", "lattice"}, {"count", "16"}, {"max_off_axis_deg", "10"}})
          .value();
  ASSERT_EQ(near_axis.size(), 4u);
  for (const View& view : near_axis) EXPECT_NEAR(view.state[1], 0.0, 1e-12);
}

TEST_F(StateSpaceTest, RandomArmStatesLookAtTheObjectAndRepeat) {
  const auto arm = Ur5InFrontOfTheObject();
  const ParamMap params = {{"count", "40"},
                           {"seed", "7"},
                           {"max_off_axis_deg", "20"},
                           {"min_distance", "0.2"},
                           {"max_distance", "0.9"}};
  const std::vector<View> views = Generate(*arm, params).value();
  ASSERT_EQ(views.size(), 40u);
  for (const View& view : views) {
    ASSERT_EQ(view.state.size(), 6u);
    EXPECT_TRUE(arm->IsFeasible(view.state));
    EXPECT_TRUE(arm->SensorPose(view.state).isApprox(view.sensor_pose, 1e-12));
    EXPECT_LE(OffAxisDeg(view.sensor_pose), 20.0 + 1e-9);
    const double distance = view.sensor_pose.translation().norm();
    EXPECT_GE(distance, 0.2);
    EXPECT_LE(distance, 0.9);
  }
  const std::vector<View> again = Generate(*arm, params).value();
  ASSERT_EQ(again.size(), views.size());
  for (std::size_t i = 0; i < views.size(); ++i) EXPECT_EQ(again[i].state, views[i].state);
  ParamMap other = params;
  other["seed"] = "8";
  EXPECT_NE(Generate(*arm, other)->front().state, views.front().state);
  // A cone no state meets gives no view once the draws run out, not a loop without end.
  EXPECT_TRUE(Generate(*arm, {{"max_off_axis_deg", "0"}, {"draws_per_view", "3"}})->empty());
}

TEST_F(StateSpaceTest, ARobotWithoutAStateSpaceIsRefusedByName) {
  const FreeFlyer flyer;
  const Status status = Generate(flyer, {}).status();
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("free_flyer"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("view_sphere"), std::string::npos) << status.message();
}

TEST_F(StateSpaceTest, ThePlannerScoresTheSampledStatesAsTheyAre) {
  // The sphere scanned once from the arm's side; the plan's views keep their sampled joints.
  const test::WorldScan scan =
      test::ScanSphere(sensor_, LookAt(Vec3(-0.6, 0, 0.1), Vec3::Zero()), Vec3::Zero(), 0.15);
  ASSERT_TRUE(model_.Integrate(scan.points, scan.origin, 3.0).ok());
  const auto arm = Ur5InFrontOfTheObject();
  ThreadPool pool(2);
  const Planner planner(pool);
  PlanRequest request;
  request.synthesis = "state_space";
  request.synthesis_params = {{"count", "24"}, {"min_distance", "0.3"}};
  request.metric = "fig";
  request.top_k = 24;
  const PlanResult result = planner.Plan(model_, sensor_, *arm, request).value();
  EXPECT_EQ(result.candidates, 24u);
  ASSERT_FALSE(result.views.empty());
  const std::vector<View> sampled = Generate(*arm, request.synthesis_params).value();
  for (const ScoredView& view : result.views) {
    const View& candidate = sampled[view.candidate_index];
    EXPECT_EQ(view.view.state, candidate.state);
    EXPECT_TRUE(view.view.sensor_pose.isApprox(candidate.sensor_pose, 0.0));
  }
}

}  // namespace
}  // namespace vantage
