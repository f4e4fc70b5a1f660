#include "ros_params.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace vantage::ros_bridge {
namespace {

double NumberOf(const XmlRpc::XmlRpcValue& value, const std::string& name) {
  if (value.getType() == XmlRpc::XmlRpcValue::TypeInt) return int(value);
  if (value.getType() == XmlRpc::XmlRpcValue::TypeDouble) return double(value);
  throw std::invalid_argument("parameter ~" + name + " must be a number");
}

std::string TextOf(XmlRpc::XmlRpcValue& item, const std::string& name, const std::string& key) {
  switch (item.getType()) {
    case XmlRpc::XmlRpcValue::TypeString:
      return std::string(item);
    case XmlRpc::XmlRpcValue::TypeInt:
      return std::to_string(int(item));
    case XmlRpc::XmlRpcValue::TypeDouble: {
      std::ostringstream text;
      text.precision(17);
      text << double(item);
      return text.str();
    }
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return bool(item) ? "true" : "false";
    default:
      throw std::invalid_argument("parameter ~" + name + "/" + key +
                                  " must be a string, a number or a boolean");
  }
}

void SetVec3(const std::vector<double>& value, v1::Vec3* proto) {
  proto->set_x(value[0]);
  proto->set_y(value[1]);
  proto->set_z(value[2]);
}

// The first line of ~token_file, else $VANTAGE_TOKEN, else none.
std::string ReadToken(const ros::NodeHandle& node) {
  std::string token_file, token;
  node.param<std::string>("token_file", token_file, "");
  if (!token_file.empty()) {
    std::ifstream file(token_file);
    if (!file || !std::getline(file, token) || token.empty()) {
      throw std::invalid_argument("~token_file " + token_file +
                                  " cannot be read, or its first line is empty");
    }
  } else if (const char* from_environment = std::getenv("VANTAGE_TOKEN"); from_environment) {
    token = from_environment;
  }
  return token;
}

}  // namespace

double NumberParam(const ros::NodeHandle& node, const std::string& name, double fallback) {
  XmlRpc::XmlRpcValue value;
  if (!node.getParam(name, value)) return fallback;
  return NumberOf(value, name);
}

int IntParam(const ros::NodeHandle& node, const std::string& name, int fallback) {
  XmlRpc::XmlRpcValue value;
  if (!node.getParam(name, value)) return fallback;
  if (value.getType() != XmlRpc::XmlRpcValue::TypeInt) {
    throw std::invalid_argument("parameter ~" + name + " must be an integer");
  }
  return int(value);
}

bool BoolParam(const ros::NodeHandle& node, const std::string& name, bool fallback) {
  XmlRpc::XmlRpcValue value;
  if (!node.getParam(name, value)) return fallback;
  if (value.getType() != XmlRpc::XmlRpcValue::TypeBoolean) {
    throw std::invalid_argument("parameter ~" + name + " must be true or false");
  }
  return bool(value);
}

std::vector<double> Vector3Param(const ros::NodeHandle& node, const std::string& name,
                                 const std::vector<double>& fallback) {
  XmlRpc::XmlRpcValue value;
  if (!node.getParam(name, value)) return fallback;
  if (value.getType() != XmlRpc::XmlRpcValue::TypeArray || value.size() != 3) {
    throw std::invalid_argument("parameter ~" + name + " must be a list of 3 numbers");
  }
  return {NumberOf(value[0], name), NumberOf(value[1], name), NumberOf(value[2], name)};
}

std::map<std::string, std::string> StrategyParams(const ros::NodeHandle& node,
                                                  const std::string& name) {
  std::map<std::string, std::string> params;
  XmlRpc::XmlRpcValue value;
  if (!node.getParam(name, value)) return params;
  if (value.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
    throw std::invalid_argument("parameter ~" + name + " must be a dict of key: value");
  }
  for (auto& [key, item] : value) params[key] = TextOf(item, name, key);
  return params;
}

void AddParams(const std::vector<std::string>& pairs, const char* field, v1::Strategy* strategy) {
  for (const std::string& pair : pairs) {
    const std::size_t equals = pair.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw std::invalid_argument(std::string(field) + ": '" + pair + "' is not key=value");
    }
    (*strategy->mutable_params())[pair.substr(0, equals)] = pair.substr(equals + 1);
  }
}

NodeParams ReadNodeParams(const ros::NodeHandle& node, const std::vector<std::string>& classes) {
  NodeParams params;
  ClientOptions& options = params.client;
  node.param<std::string>("server", options.address, "127.0.0.1:50051");
  node.param<std::string>("tls_ca", options.tls_ca, "");
  node.param<std::string>("tls_cert", options.tls_cert, "");
  node.param<std::string>("tls_key", options.tls_key, "");
  options.timeout_s = NumberParam(node, "timeout", 30.0);
  if (!(options.timeout_s > 0)) throw std::invalid_argument("parameter ~timeout must be > 0");
  options.token = ReadToken(node);

  node.param<std::string>("world_frame", params.world_frame, "world");
  params.tf_timeout_s = NumberParam(node, "tf_timeout", 0.5);
  node.param("auto_plan", params.auto_plan, false);
  params.marker_period_s = NumberParam(node, "marker_period", 1.0);
  params.marker_classes = {"occupied", "visible_unknown", "frontier"};
  node.getParam("marker_classes", params.marker_classes);
  for (const std::string& name : params.marker_classes) {
    if (std::find(classes.begin(), classes.end(), name) == classes.end()) {
      throw std::invalid_argument("~marker_classes: '" + name +
                                  "' is not occupied, unknown, visible_unknown or frontier");
    }
  }
  node.param<std::string>("cloud_topic", params.cloud_topic, "cloud");
  node.param<std::string>("robot_frame", params.robot_frame, "");
  return params;
}

namespace {

// A number parameter that is set, or none (the server's default).
template <typename Set>
void OptionalNumber(const ros::NodeHandle& node, const std::string& name, Set set) {
  if (node.hasParam(name)) set(NumberParam(node, name, 0.0));
}

void ReadNavigation(const ros::NodeHandle& node, v1::NavigationConfig* navigation) {
  navigation->set_enabled(true);
  OptionalNumber(node, "navigation_resolution", [&](double v) { navigation->set_resolution(v); });
  const bool has_min = node.hasParam("navigation_box_min");
  if (has_min != node.hasParam("navigation_box_max")) {
    throw std::invalid_argument(
        "~navigation_box_min and ~navigation_box_max: give both or neither");
  }
  if (has_min) {
    SetVec3(Vector3Param(node, "navigation_box_min", {}), navigation->mutable_box()->mutable_min());
    SetVec3(Vector3Param(node, "navigation_box_max", {}), navigation->mutable_box()->mutable_max());
  }
  OptionalNumber(node, "body_radius", [&](double v) { navigation->set_body_radius(v); });
  OptionalNumber(node, "clearing_radius", [&](double v) { navigation->set_clearing_radius(v); });
  OptionalNumber(node, "path_time_limit", [&](double v) { navigation->set_path_time_limit_s(v); });
  const std::string unknown = node.param<std::string>("unknown_space", "");
  if (unknown == "obstacle") {
    navigation->set_unknown(v1::UNKNOWN_SPACE_OBSTACLE);
  } else if (unknown == "free") {
    navigation->set_unknown(v1::UNKNOWN_SPACE_FREE);
  } else if (!unknown.empty()) {
    throw std::invalid_argument("parameter ~unknown_space must be obstacle or free, got " +
                                unknown);
  }
}

}  // namespace

v1::SessionConfig ReadSessionConfig(const ros::NodeHandle& node) {
  v1::SessionConfig config;
  v1::ModelConfig* model = config.mutable_model();
  model->set_resolution(NumberParam(node, "resolution", 0.01));
  SetVec3(Vector3Param(node, "workspace_min", {-0.3, -0.3, -0.3}),
          model->mutable_workspace()->mutable_min());
  SetVec3(Vector3Param(node, "workspace_max", {0.3, 0.3, 0.3}),
          model->mutable_workspace()->mutable_max());
  v1::SensorConfig* sensor = config.mutable_sensor();
  sensor->set_width(IntParam(node, "sensor_width", 160));
  sensor->set_height(IntParam(node, "sensor_height", 120));
  sensor->set_horizontal_fov_deg(NumberParam(node, "horizontal_fov_deg", 58.0));
  sensor->set_vertical_fov_deg(NumberParam(node, "vertical_fov_deg", 45.0));
  sensor->set_min_depth(NumberParam(node, "min_depth", 0.1));
  sensor->set_max_depth(NumberParam(node, "max_depth", 3.0));
  v1::RobotConfig* robot = config.mutable_robot();
  SetVec3(Vector3Param(node, "position_limits_min", {-3, -3, -3}),
          robot->mutable_position_limits()->mutable_min());
  SetVec3(Vector3Param(node, "position_limits_max", {3, 3, 3}),
          robot->mutable_position_limits()->mutable_max());
  if (BoolParam(node, "navigation", false)) ReadNavigation(node, config.mutable_navigation());
  return config;
}

namespace {

// The strategies: the call's, else the node's with the node's parameters; then the call's
// parameters.
void ReadStrategies(const ros::NodeHandle& node, const vantage_msgs::PlanViews::Request& call,
                    v1::PlanViewsRequest* request) {
  const std::string synthesis =
      call.synthesis.empty() ? node.param<std::string>("synthesis", "view_sphere") : call.synthesis;
  const std::string metric =
      call.metric.empty() ? node.param<std::string>("metric", "vuv") : call.metric;
  request->mutable_synthesis()->set_name(synthesis);
  request->mutable_metric()->set_name(metric);
  if (call.synthesis.empty()) {
    for (const auto& [key, value] : StrategyParams(node, "synthesis_params")) {
      (*request->mutable_synthesis()->mutable_params())[key] = value;
    }
  }
  if (call.metric.empty()) {
    for (const auto& [key, value] : StrategyParams(node, "metric_params")) {
      (*request->mutable_metric()->mutable_params())[key] = value;
    }
  }
  AddParams(call.synthesis_params, "synthesis_params", request->mutable_synthesis());
  AddParams(call.metric_params, "metric_params", request->mutable_metric());
}

// How many paths (the call's, else ~paths) and with which planner.
void ReadPathSettings(const ros::NodeHandle& node, const vantage_msgs::PlanViews::Request& call,
                      v1::PlanViewsRequest* request) {
  const int paths = call.paths > 0 ? int(call.paths) : IntParam(node, "paths", 1);
  if (paths < 0) throw std::invalid_argument("parameter ~paths must be >= 0");
  request->set_paths(std::uint32_t(paths));
  const std::string planner = node.param<std::string>("path_planner", "");
  if (planner == "rrt_connect") {
    request->set_path_planner(v1::PATH_PLANNER_RRT_CONNECT);
  } else if (planner == "grid") {
    request->set_path_planner(v1::PATH_PLANNER_GRID);
  } else if (!planner.empty()) {
    throw std::invalid_argument("parameter ~path_planner must be rrt_connect or grid, got " +
                                planner);
  }
}

}  // namespace

v1::PlanViewsRequest ReadPlanRequest(const ros::NodeHandle& node,
                                     const vantage_msgs::PlanViews::Request& call) {
  v1::PlanViewsRequest request;
  ReadStrategies(node, call, &request);
  request.set_top_k(call.top_k > 0 ? int(call.top_k) : IntParam(node, "top_k", 10));
  // When to suggest stopping (0: never), the registration overlap, the engine.
  v1::StopCriteria* stop = request.mutable_stop_criteria();
  stop->set_min_information(NumberParam(node, "stop_min_information", 0.0));
  stop->set_min_relative_information(NumberParam(node, "stop_min_relative_information", 0.0));
  stop->set_max_scans(std::uint32_t(IntParam(node, "stop_max_scans", 0)));
  request.set_min_overlap(NumberParam(node, "min_overlap", 0.0));
  const std::string engine = node.param<std::string>("engine", "");
  if (engine == "reference") {
    request.set_engine(v1::ENGINE_REFERENCE);
  } else if (engine == "fast") {
    request.set_engine(v1::ENGINE_FAST);
  } else if (!engine.empty()) {
    throw std::invalid_argument("parameter ~engine must be reference or fast, got " + engine);
  }
  if (call.greedy_set) request.set_selection(v1::SELECTION_GREEDY_SET);
  ReadPathSettings(node, call, &request);
  return request;
}

}  // namespace vantage::ros_bridge
