// vantage-sim's robots besides the free flyer: a configuration file's arm or turntable, placed
// beside the object, and the table the object then stands on.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "vantage/robots.h"
#include "vantage/sim/mesh.h"

namespace vantage::sim_client {

struct SimRobot {
  RobotKind kind = RobotKind::kFreeFlyer;
  // An arm's or a turntable's RobotConfig as its file gives it (the server's, checked as the
  // server checks it), its poses and sensor_limits in the table frame: origin on the table top
  // below the object's centre, z up.
  RobotConfig config = DefaultConfig();
  // A turntable whose file gives no sensor_pose: the camera sensor_distance from the table's axis
  // and sensor_height above the object's centre, looking at the centre.
  bool place_turntable_sensor = true;
  double sensor_distance = 0.9;
  double sensor_height = 0.3;
  // Without sensor_limits in the file: the camera stays this far above the table top.
  double min_sensor_height = 0.03;

  // A turntable's camera on a rail from 0.25 m below to 0.35 m above sensor_height.
  static RobotConfig DefaultConfig();
};

// --robot KIND with --robot-config FILE: the server's RobotConfig (proto/vantage/v1/planner.proto)
// in protobuf text form (.textproto, .pbtxt, .txtpb) or JSON (.json), of the kind --robot names;
// see client/sim/robots/. An arm's `urdf` may name a file (relative to FILE) instead of holding
// the URDF. free_flyer takes no file; an arm needs one; a turntable's is optional.
// invalid_argument naming the file, and the field or the line.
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
