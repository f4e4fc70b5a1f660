// The bridge's parameters (its private ones, ~name), read strictly: a value of the wrong type is
// std::invalid_argument naming it, not the default. Each reader reads the parameters as they are
// now (a reset re-reads the session's). C++17: Debian's ROS headers do not compile as C++20.
#pragma once

#include <ros/node_handle.h>
#include <vantage_msgs/PlanViews.h>

#include <map>
#include <string>
#include <vector>

#include "vantage/v1/planner.pb.h"
#include "vantage_client.h"

namespace vantage::ros_bridge {

namespace v1 = ::vantage::v1;

double NumberParam(const ros::NodeHandle& node, const std::string& name, double fallback);
int IntParam(const ros::NodeHandle& node, const std::string& name, int fallback);
bool BoolParam(const ros::NodeHandle& node, const std::string& name, bool fallback);
std::vector<double> Vector3Param(const ros::NodeHandle& node, const std::string& name,
                                 const std::vector<double>& fallback);
// A dict parameter of strategy parameters: strings, numbers and booleans, as the text the service
// takes ({count: 32} and {count: "32"} alike).
std::map<std::string, std::string> StrategyParams(const ros::NodeHandle& node,
                                                  const std::string& name);
// "key=value" strings (a call's) into a strategy's parameters; a string without '=' is an error.
void AddParams(const std::vector<std::string>& pairs, const char* field, v1::Strategy* strategy);

// What the node is: its server, frames, topics and markers.
struct NodeParams {
  ClientOptions client;  // the token from ~token_file, else $VANTAGE_TOKEN
  std::string world_frame = "world";
  double tf_timeout_s = 0.5;
  bool auto_plan = false;
  double marker_period_s = 1.0;
  std::vector<std::string> marker_classes;  // checked against `classes`
  std::string cloud_topic = "cloud";
  std::string robot_frame;  // the robot's body frame on tf (the paths' start); empty: none
};
NodeParams ReadNodeParams(const ros::NodeHandle& node, const std::vector<std::string>& classes);

// The session's configuration: model, sensor, robot and, with ~navigation true, the navigation
// map (~navigation_resolution, ~navigation_box_min and _max, ~body_radius, ~unknown_space
// obstacle or free, ~clearing_radius, ~path_time_limit; unset ones take the server's defaults).
v1::SessionConfig ReadSessionConfig(const ros::NodeHandle& node);

// A plan: the call's fields, and where they are empty or zero the node's parameters (a call's
// own synthesis or metric takes none of the node's parameters for it). paths is the call's or
// ~paths (default 1), path_planner ~path_planner (rrt_connect or grid); the current robot pose
// is the caller's to set.
v1::PlanViewsRequest ReadPlanRequest(const ros::NodeHandle& node,
                                     const vantage_msgs::PlanViews::Request& call);

}  // namespace vantage::ros_bridge
