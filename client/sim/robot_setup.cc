#include "robot_setup.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/json_util.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vantage/wire/conversions.h"

namespace vantage::sim_client {
namespace {

StatusOr<std::string> ReadFile(const std::string& path, const std::string& what) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return Status::InvalidArgument(what + " " + path + " cannot be read");
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// A protobuf text parser's first error, with its line and column.
class FirstError final : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, int column, const std::string& message) override {
    if (error_.empty()) {
      error_ = "line " + std::to_string(line + 1) + ", column " + std::to_string(column + 1) +
               ": " + message;
    }
  }
  const std::string& error() const { return error_; }

 private:
  std::string error_;
};

bool EndsWith(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

Status ParseRobotFile(const std::string& path, const std::string& text, v1::RobotConfig* proto) {
  if (EndsWith(path, ".json")) {
    const google::protobuf::util::Status parsed =
        google::protobuf::util::JsonStringToMessage(text, proto);
    if (!parsed.ok()) {
      return Status::InvalidArgument("--robot-config " + path + " is not a RobotConfig in JSON: " +
                                     std::string(parsed.message().data(), parsed.message().size()));
    }
    return Status::Ok();
  }
  google::protobuf::TextFormat::Parser parser;
  FirstError errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, proto)) {
    return Status::InvalidArgument(
        "--robot-config " + path +
        " is not a RobotConfig in protobuf text form: " + errors.error());
  }
  return Status::Ok();
}

// An arm's urdf that is not the URDF's text (XML begins with '<') names a file beside `path`.
Status ReadUrdfFile(const std::string& path, v1::ArmRobot* arm) {
  const std::string& urdf = arm->urdf();
  const std::size_t first = urdf.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || urdf[first] == '<') return Status::Ok();
  std::filesystem::path file(urdf);
  if (!file.is_absolute()) file = std::filesystem::path(path).parent_path() / file;
  StatusOr<std::string> text = ReadFile(file.string(), "--robot-config " + path + ": arm.urdf");
  if (!text.ok()) return text.status();
  arm->set_urdf(std::move(*text));
  return Status::Ok();
}

const char* KindOf(const v1::RobotConfig& proto) {
  switch (proto.kind_case()) {
    case v1::RobotConfig::kArm:
      return "arm";
    case v1::RobotConfig::kTurntable:
      return "turntable";
    case v1::RobotConfig::kMobileBase:
      return "mobile_base";
    case v1::RobotConfig::kComposed:
      return "composed";
    case v1::RobotConfig::kDrone:
      return "drone";
    case v1::RobotConfig::KIND_NOT_SET:
      break;
  }
  return "free_flyer";
}

void Append(const sim::Mesh& part, sim::Mesh* mesh) {
  const int offset = int(mesh->vertices.size());
  mesh->vertices.insert(mesh->vertices.end(), part.vertices.begin(), part.vertices.end());
  for (const Eigen::Vector3i& triangle : part.triangles) {
    mesh->triangles.push_back(triangle + Eigen::Vector3i::Constant(offset));
  }
}

}  // namespace

RobotConfig SimRobot::DefaultConfig() {
  RobotConfig config;
  config.turntable.rail_min = -0.25;
  config.turntable.rail_max = 0.35;
  return config;
}

StatusOr<SimRobot> LoadSimRobot(const std::string& kind, const std::string& config_file) {
  SimRobot robot;
  if (kind == "free_flyer") {
    if (!config_file.empty()) {
      return Status::InvalidArgument("--robot-config is for --robot arm or turntable");
    }
    return robot;
  }
  if (kind == "drone") {
    robot.kind = RobotKind::kDrone;
    return robot;
  }
  if (kind != "arm" && kind != "turntable") {
    return Status::InvalidArgument("--robot must be free_flyer, drone, arm or turntable, got " +
                                   kind);
  }
  robot.kind = kind == "arm" ? RobotKind::kArm : RobotKind::kTurntable;
  robot.config.kind = robot.kind;
  if (config_file.empty()) {
    if (robot.kind == RobotKind::kTurntable) return robot;
    return Status::InvalidArgument(
        "--robot arm needs --robot-config FILE (for example "
        "client/sim/robots/ur5_on_table.textproto)");
  }
  StatusOr<std::string> text = ReadFile(config_file, "--robot-config");
  if (!text.ok()) return text.status();
  v1::RobotConfig proto;
  VANTAGE_RETURN_IF_ERROR(ParseRobotFile(config_file, *text, &proto));
  if (KindOf(proto) != kind) {
    return Status::InvalidArgument("--robot-config " + config_file + " holds a " + KindOf(proto) +
                                   " (its kind field), not the " + kind + " --robot names");
  }
  if (proto.has_arm()) VANTAGE_RETURN_IF_ERROR(ReadUrdfFile(config_file, proto.mutable_arm()));
  // A turntable's camera is placed beside the object unless the file says where it is.
  robot.place_turntable_sensor = proto.has_turntable() && !proto.turntable().has_sensor_pose();
  if (robot.place_turntable_sensor) {
    proto.mutable_turntable()->mutable_sensor_pose()->mutable_orientation()->set_w(1);
  }
  // Checked as the server checks a session's robot, with its messages.
  const auto checked = [&](const Status& status) {
    return status.ok()
               ? status
               : Status::InvalidArgument("--robot-config " + config_file + ": " + status.message());
  };
  VANTAGE_RETURN_IF_ERROR(checked(wire::FromProto(proto, &robot.config)));
  StatusOr<std::shared_ptr<const Robot>> made = MakeRobot(robot.config);
  if (!made.ok()) return checked(made.status());
  return robot;
}

Status TurnUpright(const std::string& up, sim::Mesh* mesh) {
  Eigen::Matrix3f turn;
  if (up == "z") return Status::Ok();
  if (up == "y") {
    turn = Eigen::AngleAxisf(float(M_PI / 2), Eigen::Vector3f::UnitX()).toRotationMatrix();
  } else if (up == "x") {
    turn = Eigen::AngleAxisf(float(-M_PI / 2), Eigen::Vector3f::UnitY()).toRotationMatrix();
  } else {
    return Status::InvalidArgument("--up must be x, y or z, got " + up);
  }
  for (Eigen::Vector3f& vertex : mesh->vertices) vertex = turn * vertex;
  return Status::Ok();
}

StatusOr<std::vector<Box>> LoadObstacles(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& error) {
    return Status::InvalidArgument("--obstacles " + path + ": " + error.what());
  }
  const YAML::Node list = root["obstacles"];
  if (!list || !list.IsSequence()) {
    return Status::InvalidArgument("--obstacles " + path + ": obstacles must be a list");
  }
  std::vector<Box> boxes;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string entry = "--obstacles " + path + ": obstacles[" + std::to_string(i) + "]";
    Vec3 values[2];
    const char* keys[2] = {"centre", "size"};
    for (int k = 0; k < 2; ++k) {
      const YAML::Node node = list[i][keys[k]];
      if (!node || !node.IsSequence() || node.size() != 3) {
        return Status::InvalidArgument(entry + "." + keys[k] + " must be a list of 3 numbers");
      }
      for (int axis = 0; axis < 3; ++axis) {
        try {
          values[k][axis] = node[axis].as<double>();
        } catch (const YAML::Exception&) {
          return Status::InvalidArgument(entry + "." + keys[k] + " must hold numbers");
        }
      }
    }
    if (!(values[1].minCoeff() > 0) || !values[0].allFinite() || !values[1].allFinite()) {
      return Status::InvalidArgument(entry + ".size must be > 0 and finite on every axis");
    }
    boxes.push_back(Box{values[0] - 0.5 * values[1], values[0] + 0.5 * values[1]});
  }
  return boxes;
}

SimScene MakeScene(const sim::Mesh& object, const SimRobot& robot,
                   const std::vector<Box>& obstacles) {
  SimScene scene;
  scene.mesh = object;
  for (const Box& box : obstacles) {
    sim::Mesh part = sim::MakeBox(box.Size());
    const Eigen::Vector3f shift = box.Center().cast<float>();
    for (Eigen::Vector3f& vertex : part.vertices) vertex += shift;
    Append(part, &scene.mesh);
  }
  if (robot.kind == RobotKind::kFreeFlyer) return scene;
  const Box bounds = object.Bounds();
  const Vec3 centre = bounds.Center();
  constexpr double kThickness = 0.03;
  // A turntable's platter a little wider than the object; an arm's table reaches its base.
  double half = 0.6 * std::max(bounds.Size().x(), bounds.Size().y());
  if (robot.kind == RobotKind::kDrone) half = 3.0;  // the ground the object stands on
  if (robot.kind == RobotKind::kArm) {
    half = std::max(half,
                    robot.config.arm.base_pose.translation().head<2>().cwiseAbs().maxCoeff() + 0.3);
  }
  sim::Mesh table = sim::MakeBox(Vec3(2 * half, 2 * half, kThickness));
  const Eigen::Vector3f shift(float(centre.x()), float(centre.y()),
                              float(bounds.min.z() - 0.5 * kThickness));
  for (Eigen::Vector3f& vertex : table.vertices) vertex += shift;
  Append(table, &scene.mesh);
  scene.table_top = bounds.min.z();
  return scene;
}

RobotConfig PlaceRobot(const SimRobot& robot, const Box& object_bounds, double table_top,
                       const FreeFlyerConfig& flyer) {
  RobotConfig config = robot.config;
  static_cast<FreeFlyerConfig&>(config) = flyer;
  config.kind = robot.kind;
  const Vec3 centre = object_bounds.Center();
  Pose table = Pose::Identity();  // origin on the table top below the object's centre
  table.translation() = Vec3(centre.x(), centre.y(), table_top);
  if (robot.config.sensor_limits) {
    config.sensor_limits = Box{robot.config.sensor_limits->min + table.translation(),
                               robot.config.sensor_limits->max + table.translation()};
  }
  if (robot.kind == RobotKind::kArm) {
    config.arm.base_pose = table * robot.config.arm.base_pose;
    if (!robot.config.sensor_limits) {  // the camera stays above the table
      const double reach = 3.0;
      config.sensor_limits =
          Box{Vec3(centre.x() - reach, centre.y() - reach, table_top + robot.min_sensor_height),
              Vec3(centre.x() + reach, centre.y() + reach, table_top + reach)};
    }
  } else if (robot.kind == RobotKind::kDrone) {
    // The ground the object stands on is the floor; the position limits are the geofence.
    config.drone.floor_z = table_top;
  } else if (robot.kind == RobotKind::kTurntable) {
    TurntableConfig& turntable = config.turntable;
    turntable.table_pose = table * robot.config.turntable.table_pose;
    turntable.sensor_pose =
        robot.place_turntable_sensor
            ? LookAt(centre + Vec3(robot.sensor_distance, 0, robot.sensor_height), centre)
            : table * robot.config.turntable.sensor_pose;
  }
  return config;
}

}  // namespace vantage::sim_client
