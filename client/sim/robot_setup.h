// vantage-sim's robots besides the free flyer: a configuration file's arm or turntable, placed
// beside the object, and the table the object then stands on.
#pragma once

#include <limits>
#include <string>

#include "vantage/robots.h"
#include "vantage/sim/mesh.h"

namespace vantage::sim_client {

struct SimRobot {
  RobotKind kind = RobotKind::kFreeFlyer;
  // An arm: its chain, base_pose in the table frame (origin on the table top below the object's
  // centre, z up).
  ArmConfig arm;
  double min_sensor_height = 0.03;  // above the table top
  // A turntable: the camera beside the table, on an optional vertical rail.
  double sensor_distance = 0.9;  // from the table axis
  double sensor_height = 0.3;    // above the object's centre, at rail height 0
  double rail_min = -0.25;
  double rail_max = 0.35;
  bool continuous = true;
  double min_angle = -M_PI;
  double max_angle = M_PI;
};

// --robot KIND with --robot-config FILE (YAML; see client/sim/robots/). free_flyer takes no file;
// an arm needs one; a turntable's is optional. invalid_argument naming the file and the key.
StatusOr<SimRobot> LoadSimRobot(const std::string& kind, const std::string& config_file);

// Turns a mesh whose up axis is `up` (x, y or z) so that it is z.
Status TurnUpright(const std::string& up, sim::Mesh* mesh);

// The object on a table for an arm or a turntable: a slab 3 cm thick whose top touches the
// object's lowest point, under the object and (an arm) its base. The free flyer's scene is the
// object alone (table_top is then -infinity).
struct SimScene {
  sim::Mesh mesh;
  double table_top = -std::numeric_limits<double>::infinity();
};
// `obstacles`: boxes besides the object (a pole, a wall), part of the scene the sensor sees and the
// paths are checked against.
SimScene MakeScene(const sim::Mesh& object, const SimRobot& robot,
                   const std::vector<Box>& obstacles = {});

// A YAML file of obstacles: `obstacles:` a list of {centre: [x, y, z], size: [sx, sy, sz]} boxes
// in the world (the object's frame, z up); errors name the file and the entry.
StatusOr<std::vector<Box>> LoadObstacles(const std::string& path);

// The session's robot in the world, beside an object with these bounds standing on table_top.
// The free flyer's is `flyer` as it is.
RobotConfig PlaceRobot(const SimRobot& robot, const Box& object_bounds, double table_top,
                       const FreeFlyerConfig& flyer);

}  // namespace vantage::sim_client
