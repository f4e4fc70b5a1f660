// vantage-sim's robots: the object on a table, a turntable's and an arm's views, what they can
// reach at all, and the robot configuration files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "reconstruction.h"
#include "robot_setup.h"
#include "server.h"
#include "vantage/sim/objects.h"
#include "visible_surface.h"

namespace vantage::sim_client {
namespace {

using ::testing::HasSubstr;

const std::string kRobots = std::string(VANTAGE_SOURCE_DIR) + "/client/sim/robots";

// The box (0.3 x 0.21 x 0.15 m) on the table, coarse and quick.
SimConfig BoxOnATable(RobotKind kind) {
  SimConfig config;
  config.object = "box";
  config.size = 0.3;
  config.resolution = 0.02;
  config.width = 48;
  config.height = 36;
  config.max_views = 4;
  config.coverage_samples = 5000;
  config.synthesis = "state_space";
  config.robot.kind = kind;
  return config;
}

sim::Mesh Box(const SimConfig& config) { return sim::LoadObject("box", config.size).value(); }

TEST(RobotsSim, ATurntableCirclesTheBoxOnItsTable) {
  SimConfig config = BoxOnATable(RobotKind::kTurntable);
  config.synthesis_params = {{"sampling", "lattice"}, {"count", "16"}};
  const sim::Mesh mesh = Box(config);
  std::unique_ptr<Backend> backend = MakeInProcessBackend(2);
  const SimResult result = RunReconstruction(config, mesh, *backend).value();
  ASSERT_EQ(result.steps.size(), 4u);
  for (const StepRecord& step : result.steps) {
    // Every view is 0.9 m from the table's axis, between the rail's ends.
    const Vec3 p = step.sensor_pose.translation();
    EXPECT_NEAR(p.head<2>().norm(), 0.9, 1e-9);
    EXPECT_GE(p.z(), 0.3 - 0.25 - 1e-9);
    EXPECT_LE(p.z(), 0.3 + 0.35 + 1e-9);
  }
  EXPECT_GT(result.steps.back().coverage, result.steps.front().coverage);
  EXPECT_GT(result.steps.back().coverage, 0.8);
  // Left out: the bottom (0.063 of 0.279 m^2) and a 2 cm strip of the sides (1.02 m x 0.02 m).
  EXPECT_NEAR(double(result.samples_on_table) / double(config.coverage_samples),
              (0.063 + 1.02 * 0.02) / 0.279, 0.02);
}

TEST(RobotsSim, TheFreeFlyerAndADroneFlyPathsThatMissTheTrueScene) {
  for (const RobotKind kind : {RobotKind::kFreeFlyer, RobotKind::kDrone}) {
    SCOPED_TRACE(RobotKindName(kind));
    SimConfig config = BoxOnATable(kind);
    config.synthesis = "view_sphere";
    config.fly_paths = true;
    config.body_radius = 0.15;
    config.max_views = 5;
    const sim::Mesh mesh = Box(config);
    std::unique_ptr<Backend> backend = MakeInProcessBackend(2);
    const SimResult result = RunReconstruction(config, mesh, *backend).value();
    ASSERT_EQ(result.steps.size(), 5u);
    const FlightFigures& flight = result.flight;
    EXPECT_EQ(flight.paths, 4);
    EXPECT_EQ(flight.straight_moves, 0);
    // Every path was replayed against the mesh (and, for the drone, the ground under it).
    EXPECT_EQ(flight.collisions, 0);
    EXPECT_GE(flight.least_clearance, config.body_radius);
    EXPECT_GE(flight.travelled_m, flight.straight_m - 1e-9);
    if (kind == RobotKind::kDrone) {
      for (const StepRecord& step : result.steps) {
        EXPECT_GE(step.sensor_pose.translation().z(), mesh.Bounds().min.z() + 0.15 - 1e-9);
        EXPECT_NEAR(step.sensor_pose.linear().col(0).z(), 0.0, 1e-9);  // a level horizon
      }
    }
    EXPECT_GT(result.steps.back().coverage, result.steps.front().coverage);
  }
}

TEST(RobotsSim, PathsGoRoundAPoleAndAWallBesideTheObject) {
  SimConfig config = BoxOnATable(RobotKind::kFreeFlyer);
  config.synthesis = "view_sphere";
  config.fly_paths = true;
  config.body_radius = 0.15;
  config.max_views = 6;
  config.obstacles =
      LoadObstacles(std::string(VANTAGE_SOURCE_DIR) + "/client/sim/scenes/pole.yaml").value();
  ASSERT_EQ(config.obstacles.size(), 2u);
  const sim::Mesh mesh = Box(config);
  std::unique_ptr<Backend> backend = MakeInProcessBackend(2);
  const SimResult result = RunReconstruction(config, mesh, *backend).value();
  // The paths are replayed against the object, the pole and the wall.
  EXPECT_EQ(result.flight.collisions, 0);
  EXPECT_GE(result.flight.least_clearance, config.body_radius);
  EXPECT_EQ(result.flight.straight_moves, 0);
  // A bad file names the entry.
  const std::string bad = ::testing::TempDir() + "/bad_obstacles.yaml";
  std::ofstream(bad) << "obstacles:\n  - centre: [0, 0]\n    size: [1, 1, 1]\n";
  EXPECT_THAT(LoadObstacles(bad).status().message(),
              HasSubstr("obstacles[0].centre must be a list of 3 numbers"));
}

TEST(RobotsSim, AnArmMovesAlongJointPathsThatMissTheBoxAndTheTable) {
  SimConfig config = BoxOnATable(RobotKind::kArm);
  config.robot = LoadSimRobot("arm", kRobots + "/ur5_on_table.textproto").value();
  config.synthesis_params = {{"count", "24"}, {"min_distance", "0.25"}, {"max_distance", "0.8"}};
  config.fly_paths = true;
  config.link_radius = 0.04;
  config.max_views = 5;
  const sim::Mesh mesh = Box(config);
  std::unique_ptr<Backend> backend = MakeInProcessBackend(2);
  const SimResult result = RunReconstruction(config, mesh, *backend).value();
  ASSERT_EQ(result.steps.size(), 5u);
  const FlightFigures& flight = result.flight;
  EXPECT_EQ(flight.paths, 4);
  EXPECT_EQ(flight.straight_moves, 0);
  // Every state along every joint path was replayed against the box and the table: each link's
  // core keeps a link radius from them.
  EXPECT_EQ(flight.collisions, 0);
  EXPECT_GE(flight.least_clearance, config.link_radius);
  EXPECT_GT(flight.travelled_m, 0.0);
  EXPECT_GT(result.steps.back().coverage, result.steps.front().coverage);
}

TEST(RobotsSim, AnArmStaysAboveTheTableAndAgreesOverGrpc) {
  SimConfig config = BoxOnATable(RobotKind::kArm);
  config.robot = LoadSimRobot("arm", kRobots + "/ur5_on_table.textproto").value();
  config.synthesis_params = {{"count", "24"}, {"min_distance", "0.25"}, {"max_distance", "0.8"}};
  const sim::Mesh mesh = Box(config);
  const double table_top = mesh.Bounds().min.z();
  std::unique_ptr<Backend> local = MakeInProcessBackend(2);
  const SimResult in_process = RunReconstruction(config, mesh, *local).value();

  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.threads = 2;
  auto server = server::VantageServer::Start(options).value();
  std::unique_ptr<Backend> remote = MakeGrpcBackend("127.0.0.1:" + std::to_string(server->port()));
  const SimResult over_grpc = RunReconstruction(config, mesh, *remote).value();
  remote->Close();

  ASSERT_EQ(in_process.steps.size(), 4u);
  ASSERT_EQ(over_grpc.steps.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const Vec3 p = in_process.steps[i].sensor_pose.translation();
    EXPECT_GE(p.z(), table_top + 0.03 - 1e-6) << i;  // min_sensor_height
    // The arm stands at -0.55 m: nothing beyond its reach of about 1 m.
    EXPECT_LT((p - Vec3(-0.55, 0, table_top)).norm(), 1.0) << i;
    EXPECT_TRUE(over_grpc.steps[i].sensor_pose.isApprox(in_process.steps[i].sensor_pose, 1e-6))
        << i;
    EXPECT_NEAR(over_grpc.steps[i].coverage, in_process.steps[i].coverage, 0.01) << i;
  }
  EXPECT_GT(in_process.steps.back().coverage, in_process.steps.front().coverage);
}

TEST(RobotsSim, WhatATurntableCanSeeDependsOnItsCameraHeight) {
  // A fixed camera level with the box's centre never sees its top; one 0.3 m above does.
  SimConfig config = BoxOnATable(RobotKind::kTurntable);
  config.robot.config.turntable.rail_min = config.robot.config.turntable.rail_max = 0;
  config.robot.sensor_height = 0;
  const sim::Mesh mesh = Box(config);
  const ReachableFigures figures = ReachableCoverage(config, mesh, 64).value();
  EXPECT_EQ(figures.views, 64u);  // a lattice of 64 table angles
  const double level = figures.coverage;
  // The sides less their 2 cm strip, of all but the bottom and strip (0.1326 of 0.1956 m^2),
  // plus the top's rim within the 2 cm tolerance of the sides (up to 0.0204 m^2 more).
  EXPECT_GT(level, 0.1326 / 0.1956 - 0.03);
  EXPECT_LT(level, (0.1326 + 0.0204) / 0.1956 + 0.03);
  config.robot.sensor_height = 0.3;
  EXPECT_GT(ReachableCoverage(config, mesh, 64)->coverage, 0.97);
}

TEST(RobotsSim, RobotFilesAreTheServersRobotConfigCheckedAsTheServerChecksIt) {
  const std::string dir = ::testing::TempDir() + "/vantage_robot_files_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const auto message = [](const StatusOr<SimRobot>& robot) {
    return robot.ok() ? std::string("ok") : robot.status().message();
  };
  // The shipped files load: the URDF named beside the file is read in.
  const SimRobot ur5 = LoadSimRobot("arm", kRobots + "/ur5_on_table.textproto").value();
  EXPECT_EQ(ur5.config.arm.base_link, "base");
  EXPECT_THAT(ur5.config.arm.urdf, HasSubstr("<robot"));
  EXPECT_NEAR(ur5.config.arm.base_pose.translation().x(), -0.55, 1e-12);
  EXPECT_EQ(ur5.config.arm.joint_weights, (std::vector<double>{1, 1, 1, 0.5, 0.5, 0.5}));
  // The turntable's text and JSON forms are one robot.
  const SimRobot text = LoadSimRobot("turntable", kRobots + "/turntable.textproto").value();
  const SimRobot json = LoadSimRobot("turntable", kRobots + "/turntable.json").value();
  for (const SimRobot* turntable : {&text, &json}) {
    EXPECT_DOUBLE_EQ(turntable->config.turntable.rail_min, -0.25);
    EXPECT_DOUBLE_EQ(turntable->config.turntable.rail_max, 0.35);
    EXPECT_TRUE(turntable->config.turntable.continuous);
    EXPECT_TRUE(turntable->place_turntable_sensor);
  }
  EXPECT_TRUE(LoadSimRobot("turntable", "").ok());  // the defaults
  EXPECT_THAT(message(LoadSimRobot("arm", "")), HasSubstr("--robot arm needs --robot-config"));
  EXPECT_THAT(message(LoadSimRobot("submarine", "")),
              HasSubstr("free_flyer, drone, arm or turntable"));
  EXPECT_THAT(message(LoadSimRobot("free_flyer", "x.textproto")),
              HasSubstr("--robot-config is for"));
  EXPECT_THAT(message(LoadSimRobot("arm", dir + "/missing.textproto")),
              HasSubstr("cannot be read"));
  // Text the parser refuses says where; a field the message lacks is named.
  EXPECT_THAT(message(LoadSimRobot("arm", write("a.textproto", "arm { urdf: [1 }"))),
              HasSubstr("is not a RobotConfig in protobuf text form: line 1"));
  EXPECT_THAT(message(LoadSimRobot("arm", write("b.textproto", "arm { reach: 2 }"))),
              HasSubstr("reach"));
  EXPECT_THAT(message(LoadSimRobot("arm", write("b.json", "{\"arm\": {\"reach\": 2}}"))),
              HasSubstr("is not a RobotConfig in JSON"));
  EXPECT_THAT(message(LoadSimRobot("arm", write("c.textproto", "arm { urdf: \"none.urdf\" }"))),
              HasSubstr("arm.urdf " + dir + "/none.urdf cannot be read"));
  EXPECT_THAT(message(LoadSimRobot("arm", write("d.textproto", "turntable { }"))),
              HasSubstr("holds a turntable (its kind field), not the arm --robot names"));
  // The server's own checks, with its field names.
  EXPECT_THAT(message(LoadSimRobot("arm", write("e.textproto", "arm { base_link: \"b\" }"))),
              HasSubstr("robot.arm"));
  EXPECT_THAT(
      message(LoadSimRobot("arm", write("g.textproto", "arm { dh { a: 0.1 min: 1 max: 0 } }"))),
      HasSubstr("robot.arm.dh[0]"));
  EXPECT_THAT(message(LoadSimRobot(
                  "turntable", write("h.textproto", "turntable { rail_min: 0.5 rail_max: 0.1 }"))),
              HasSubstr("robot.turntable.rail"));
  // A DH arm loads as well as a URDF one; a turntable with its sensor's pose keeps it.
  EXPECT_TRUE(
      LoadSimRobot("arm", write("k.textproto", "arm { dh { a: 0.3 d: 0.1 } dh { a: 0.2 } }")).ok());
  const SimRobot placed =
      LoadSimRobot("turntable",
                   write("m.textproto",
                         "turntable { sensor_pose { position { x: 1 z: 0.2 } orientation { w: 1 "
                         "} } continuous: false min_angle: 0.1 max_angle: 1.5 }"))
          .value();
  EXPECT_FALSE(placed.place_turntable_sensor);
  EXPECT_DOUBLE_EQ(placed.config.turntable.sensor_pose.translation().x(), 1.0);
  EXPECT_DOUBLE_EQ(placed.config.turntable.max_angle, 1.5);
  std::filesystem::remove_all(dir);
}

TEST(RobotsSim, TurnUprightTurnsTheUpAxisToZ) {
  sim::Mesh mesh;
  mesh.vertices = {Eigen::Vector3f(0, 1, 0), Eigen::Vector3f(1, 0, 0)};
  ASSERT_TRUE(TurnUpright("y", &mesh).ok());
  EXPECT_TRUE(mesh.vertices[0].isApprox(Eigen::Vector3f(0, 0, 1), 1e-6f));
  EXPECT_TRUE(mesh.vertices[1].isApprox(Eigen::Vector3f(1, 0, 0), 1e-6f));
  ASSERT_TRUE(TurnUpright("x", &mesh).ok());
  EXPECT_TRUE(mesh.vertices[1].isApprox(Eigen::Vector3f(0, 0, 1), 1e-6f));
  EXPECT_THAT(TurnUpright("w", &mesh).message(), HasSubstr("--up must be x, y or z"));
}

}  // namespace
}  // namespace vantage::sim_client
