#include "robot_setup.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace vantage::sim_client {
namespace {

constexpr double kDegree = M_PI / 180.0;

// One configuration file's keys, read with messages that name the file and the key.
class ConfigFile {
 public:
  ConfigFile(YAML::Node root, std::string path) : root_(std::move(root)), path_(std::move(path)) {}

  Status CheckKeys(const std::set<std::string>& allowed) const {
    if (!root_.IsMap()) return Error("", "must be a mapping of keys to values");
    for (const auto& entry : root_) {
      const std::string key = entry.first.Scalar();
      if (!allowed.count(key)) {
        std::string list;
        for (const std::string& name : allowed) list += (list.empty() ? "" : ", ") + name;
        return Error(key, "is not a key of this robot; the keys are " + list);
      }
    }
    return Status::Ok();
  }
  bool Has(const std::string& key) const { return bool(root_[key]); }
  Status Double(const std::string& key, double* value) const {
    if (!Has(key)) return Status::Ok();
    try {
      *value = root_[key].as<double>();
    } catch (const YAML::Exception&) {
      return Error(key, "must be a number");
    }
    if (!std::isfinite(*value)) return Error(key, "must be finite");
    return Status::Ok();
  }
  Status Int(const std::string& key, int* value) const {
    if (!Has(key)) return Status::Ok();
    try {
      *value = root_[key].as<int>();
    } catch (const YAML::Exception&) {
      return Error(key, "must be an integer");
    }
    return Status::Ok();
  }
  Status Bool(const std::string& key, bool* value) const {
    if (!Has(key)) return Status::Ok();
    try {
      *value = root_[key].as<bool>();
    } catch (const YAML::Exception&) {
      return Error(key, "must be true or false");
    }
    return Status::Ok();
  }
  Status String(const std::string& key, std::string* value) const {
    if (!Has(key)) return Status::Ok();
    if (!root_[key].IsScalar()) return Error(key, "must be a string");
    *value = root_[key].Scalar();
    return Status::Ok();
  }
  // A list of numbers, of `size` entries unless size is 0.
  Status Numbers(const std::string& key, std::size_t size, std::vector<double>* values) const {
    if (!Has(key)) return Status::Ok();
    const YAML::Node node = root_[key];
    const std::string shape = size ? "a list of " + std::to_string(size) + " numbers" : "a list";
    if (!node.IsSequence() || (size && node.size() != size)) return Error(key, "must be " + shape);
    values->clear();
    for (const YAML::Node& item : node) {
      try {
        values->push_back(item.as<double>());
      } catch (const YAML::Exception&) {
        return Error(key, "must be " + shape + " of numbers");
      }
      if (!std::isfinite(values->back())) return Error(key, "must hold finite numbers");
    }
    return Status::Ok();
  }
  const YAML::Node& root() const { return root_; }
  // A file named relative to this one.
  std::string Relative(const std::string& name) const {
    const std::filesystem::path file(name);
    if (file.is_absolute()) return name;
    return (std::filesystem::path(path_).parent_path() / file).string();
  }
  Status Error(const std::string& key, const std::string& what) const {
    return Status::InvalidArgument("--robot-config " + path_ + (key.empty() ? "" : ": " + key) +
                                   " " + what);
  }

 private:
  YAML::Node root_;
  std::string path_;
};

StatusOr<std::string> ReadFile(const std::string& path, const std::string& what) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return Status::InvalidArgument(what + " " + path + " cannot be read");
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

Pose PoseOf(const std::vector<double>& xyz, const std::vector<double>& rpy_deg) {
  Pose pose = Pose::Identity();
  pose.translation() = Vec3(xyz[0], xyz[1], xyz[2]);
  pose.linear() = (Eigen::AngleAxisd(rpy_deg[2] * kDegree, Vec3::UnitZ()) *
                   Eigen::AngleAxisd(rpy_deg[1] * kDegree, Vec3::UnitY()) *
                   Eigen::AngleAxisd(rpy_deg[0] * kDegree, Vec3::UnitX()))
                      .toRotationMatrix();
  return pose;
}

Status LoadArm(const ConfigFile& file, SimRobot* robot) {
  VANTAGE_RETURN_IF_ERROR(
      file.CheckKeys({"urdf", "base_link", "tip_link", "dh", "modified_dh", "base_position",
                      "base_yaw_deg", "sensor_mount_xyz", "sensor_mount_rpy_deg", "joint_weights",
                      "ik_attempts", "min_sensor_height"}));
  ArmConfig& arm = robot->arm;
  std::string urdf_file;
  VANTAGE_RETURN_IF_ERROR(file.String("urdf", &urdf_file));
  if (!urdf_file.empty()) {
    StatusOr<std::string> urdf = ReadFile(file.Relative(urdf_file), "--robot-config urdf");
    if (!urdf.ok()) return urdf.status();
    arm.urdf = std::move(*urdf);
  }
  VANTAGE_RETURN_IF_ERROR(file.String("base_link", &arm.base_link));
  VANTAGE_RETURN_IF_ERROR(file.String("tip_link", &arm.tip_link));
  if (file.Has("dh")) {
    const YAML::Node rows = file.root()["dh"];
    if (!rows.IsSequence()) return file.Error("dh", "must be a list of joints");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const ConfigFile row(rows[i], "");
      const std::string name = "dh[" + std::to_string(i) + "]";
      if (!rows[i].IsMap()) return file.Error(name, "must be a mapping of keys to values");
      if (Status keys =
              row.CheckKeys({"a", "alpha_deg", "d", "theta_deg", "prismatic", "min", "max"});
          !keys.ok()) {
        return file.Error(name, keys.message().substr(keys.message().find(':') + 2));
      }
      DhJoint joint;
      double alpha_deg = 0, theta_deg = 0;
      for (const auto& [key, value] : {std::pair<const char*, double*>{"a", &joint.a},
                                       {"alpha_deg", &alpha_deg},
                                       {"d", &joint.d},
                                       {"theta_deg", &theta_deg},
                                       {"min", &joint.min},
                                       {"max", &joint.max}}) {
        if (!row.Double(key, value).ok()) return file.Error(name + "." + key, "must be a number");
      }
      if (!row.Bool("prismatic", &joint.prismatic).ok()) {
        return file.Error(name + ".prismatic", "must be true or false");
      }
      joint.alpha = alpha_deg * kDegree;
      joint.theta = theta_deg * kDegree;
      arm.dh.push_back(joint);
    }
  }
  VANTAGE_RETURN_IF_ERROR(file.Bool("modified_dh", &arm.modified_dh));
  if (arm.urdf.empty() == arm.dh.empty()) {
    return file.Error("", "an arm needs exactly one of urdf (with base_link and tip_link) or dh");
  }
  std::vector<double> base = {0, 0, 0}, mount_xyz = {0, 0, 0}, mount_rpy = {0, 0, 0};
  double yaw_deg = 0;
  VANTAGE_RETURN_IF_ERROR(file.Numbers("base_position", 3, &base));
  VANTAGE_RETURN_IF_ERROR(file.Double("base_yaw_deg", &yaw_deg));
  VANTAGE_RETURN_IF_ERROR(file.Numbers("sensor_mount_xyz", 3, &mount_xyz));
  VANTAGE_RETURN_IF_ERROR(file.Numbers("sensor_mount_rpy_deg", 3, &mount_rpy));
  VANTAGE_RETURN_IF_ERROR(file.Numbers("joint_weights", 0, &arm.joint_weights));
  VANTAGE_RETURN_IF_ERROR(file.Int("ik_attempts", &arm.ik_attempts));
  VANTAGE_RETURN_IF_ERROR(file.Double("min_sensor_height", &robot->min_sensor_height));
  arm.base_pose = PoseOf(base, {0, 0, yaw_deg});
  arm.sensor_mount = PoseOf(mount_xyz, mount_rpy);
  // The chain itself is checked where it is made, with the core's messages.
  if (StatusOr<std::unique_ptr<Robot>> made = MakeArm(arm); !made.ok()) {
    return file.Error("", made.status().message());
  }
  return Status::Ok();
}

Status LoadTurntable(const ConfigFile& file, SimRobot* robot) {
  VANTAGE_RETURN_IF_ERROR(file.CheckKeys(
      {"sensor_distance", "sensor_height", "rail", "continuous", "angle_limits_deg"}));
  VANTAGE_RETURN_IF_ERROR(file.Double("sensor_distance", &robot->sensor_distance));
  VANTAGE_RETURN_IF_ERROR(file.Double("sensor_height", &robot->sensor_height));
  std::vector<double> rail = {robot->rail_min, robot->rail_max};
  VANTAGE_RETURN_IF_ERROR(file.Numbers("rail", 2, &rail));
  robot->rail_min = rail[0], robot->rail_max = rail[1];
  VANTAGE_RETURN_IF_ERROR(file.Bool("continuous", &robot->continuous));
  std::vector<double> limits = {-180, 180};
  if (file.Has("angle_limits_deg") && robot->continuous) {
    return file.Error("angle_limits_deg", "needs continuous: false (a continuous table has none)");
  }
  VANTAGE_RETURN_IF_ERROR(file.Numbers("angle_limits_deg", 2, &limits));
  robot->min_angle = limits[0] * kDegree, robot->max_angle = limits[1] * kDegree;
  if (robot->sensor_distance <= 0) return file.Error("sensor_distance", "must be > 0");
  if (robot->rail_min > robot->rail_max) return file.Error("rail", "must be [min, max]");
  if (robot->min_angle > robot->max_angle) {
    return file.Error("angle_limits_deg", "must be [min, max]");
  }
  return Status::Ok();
}

void Append(const sim::Mesh& part, sim::Mesh* mesh) {
  const int offset = int(mesh->vertices.size());
  mesh->vertices.insert(mesh->vertices.end(), part.vertices.begin(), part.vertices.end());
  for (const Eigen::Vector3i& triangle : part.triangles) {
    mesh->triangles.push_back(triangle + Eigen::Vector3i::Constant(offset));
  }
}

}  // namespace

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
  if (config_file.empty()) {
    if (robot.kind == RobotKind::kTurntable) return robot;
    return Status::InvalidArgument(
        "--robot arm needs --robot-config FILE (for example client/sim/robots/ur5_on_table.yaml)");
  }
  StatusOr<std::string> text = ReadFile(config_file, "--robot-config");
  if (!text.ok()) return text.status();
  YAML::Node root;
  try {
    root = YAML::Load(*text);
  } catch (const YAML::Exception& error) {
    return Status::InvalidArgument("--robot-config " + config_file + " is not YAML: " + error.msg);
  }
  const ConfigFile file(root, config_file);
  VANTAGE_RETURN_IF_ERROR(robot.kind == RobotKind::kArm ? LoadArm(file, &robot)
                                                        : LoadTurntable(file, &robot));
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
    half = std::max(half, robot.arm.base_pose.translation().head<2>().cwiseAbs().maxCoeff() + 0.3);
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
  RobotConfig config;
  static_cast<FreeFlyerConfig&>(config) = flyer;
  config.kind = robot.kind;
  const Vec3 centre = object_bounds.Center();
  Pose table = Pose::Identity();  // origin on the table top below the object's centre
  table.translation() = Vec3(centre.x(), centre.y(), table_top);
  if (robot.kind == RobotKind::kArm) {
    config.arm = robot.arm;
    config.arm.base_pose = table * robot.arm.base_pose;
    // The camera stays above the table: the service has no collision model of the links.
    const double reach = 3.0;
    config.sensor_limits =
        Box{Vec3(centre.x() - reach, centre.y() - reach, table_top + robot.min_sensor_height),
            Vec3(centre.x() + reach, centre.y() + reach, table_top + reach)};
  } else if (robot.kind == RobotKind::kDrone) {
    // The ground the object stands on is the floor; the position limits are the geofence.
    config.drone.floor_z = table_top;
  } else if (robot.kind == RobotKind::kTurntable) {
    TurntableConfig& turntable = config.turntable;
    turntable.table_pose = table;
    turntable.sensor_pose =
        LookAt(centre + Vec3(robot.sensor_distance, 0, robot.sensor_height), centre);
    turntable.rail_min = robot.rail_min, turntable.rail_max = robot.rail_max;
    turntable.continuous = robot.continuous;
    turntable.min_angle = robot.min_angle, turntable.max_angle = robot.max_angle;
  }
  return config;
}

}  // namespace vantage::sim_client
