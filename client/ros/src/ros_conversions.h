// Every conversion between ROS messages and the service's messages the bridge makes, in one
// place. C++17: Debian's ROS headers do not compile as C++20.
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>
#include <sensor_msgs/PointCloud2.h>
#include <vantage_msgs/ModelStats.h>
#include <vantage_msgs/ScoredView.h>

#include <string>

#include "cloud_conversion.h"
#include "vantage/v1/planner.pb.h"

namespace vantage::ros_bridge {

namespace v1 = ::vantage::v1;

inline geometry_msgs::Pose ToRos(const v1::Pose& pose) {
  geometry_msgs::Pose out;
  out.position.x = pose.position().x();
  out.position.y = pose.position().y();
  out.position.z = pose.position().z();
  out.orientation.w = pose.orientation().w();
  out.orientation.x = pose.orientation().x();
  out.orientation.y = pose.orientation().y();
  out.orientation.z = pose.orientation().z();
  return out;
}

// A position (x, y, z) and a quaternion (w, x, y, z) of any ROS message type.
template <typename Position, typename Quaternion>
v1::Pose PoseFromRos(const Position& position, const Quaternion& orientation) {
  v1::Pose out;
  out.mutable_position()->set_x(position.x);
  out.mutable_position()->set_y(position.y);
  out.mutable_position()->set_z(position.z);
  out.mutable_orientation()->set_w(orientation.w);
  out.mutable_orientation()->set_x(orientation.x);
  out.mutable_orientation()->set_y(orientation.y);
  out.mutable_orientation()->set_z(orientation.z);
  return out;
}

inline v1::Pose FromRos(const geometry_msgs::Pose& pose) {
  return PoseFromRos(pose.position, pose.orientation);
}

inline v1::Pose FromRos(const geometry_msgs::Transform& transform) {
  return PoseFromRos(transform.translation, transform.rotation);
}

// The cloud's layout and bytes (borrowed from the message) for CheckCloud and ConvertCloud.
inline CloudBytes CloudBytesOf(const sensor_msgs::PointCloud2& cloud) {
  CloudBytes out;
  out.width = cloud.width;
  out.height = cloud.height;
  out.point_step = cloud.point_step;
  out.row_step = cloud.row_step;
  out.is_bigendian = cloud.is_bigendian;
  for (const sensor_msgs::PointField& field : cloud.fields) {
    out.fields.push_back({field.name, field.datatype, field.offset});
  }
  out.data = cloud.data.data();
  out.size = cloud.data.size();
  return out;
}

// A path's waypoints (body poses in the world frame), each stamped like the path.
inline nav_msgs::Path ToRos(const v1::Path& path, const std::string& frame,
                            const ros::Time& stamp) {
  nav_msgs::Path out;
  out.header.frame_id = frame;
  out.header.stamp = stamp;
  for (const v1::Pose& waypoint : path.waypoints()) {
    geometry_msgs::PoseStamped pose;
    pose.header = out.header;
    pose.pose = ToRos(waypoint);
    out.poses.push_back(pose);
  }
  return out;
}

// The reachability enum's numbers are ScoredView.msg's constants.
static_assert(int(vantage_msgs::ScoredView::REACHABILITY_NO_PATH) == int(v1::REACHABILITY_NO_PATH));

inline vantage_msgs::ScoredView ToRos(const v1::ScoredView& view, const std::string& frame,
                                      const ros::Time& stamp) {
  vantage_msgs::ScoredView out;
  out.pose.header.frame_id = frame;
  out.pose.header.stamp = stamp;
  out.pose.pose = ToRos(view.sensor_pose());
  out.score = view.score();
  out.utility = view.utility();
  out.motion_cost = view.motion_cost();
  out.feasible = view.feasible();
  out.robot_state.assign(view.robot_state().begin(), view.robot_state().end());
  out.stats.occupied = view.stats().occupied();
  out.stats.free = view.stats().free();
  out.stats.unknown = view.stats().unknown();
  out.stats.rays = view.stats().rays();
  out.stats.rays_hit_occupied = view.stats().rays_hit_occupied();
  out.robot_pose = ToRos(view.robot_pose());
  out.reachability = std::uint8_t(view.reachability());
  out.path = ToRos(view.path(), frame, stamp);
  out.path_length = view.path().length();
  out.path_clearance = view.path().min_clearance();
  out.path_error = view.path_error();
  return out;
}

// The model after a cloud (stamped with the cloud), and the clouds dropped so far.
inline vantage_msgs::ModelStats ToRos(const v1::IntegrateScanResponse& response,
                                      const std::string& frame, const ros::Time& stamp,
                                      std::uint64_t dropped) {
  vantage_msgs::ModelStats stats;
  stats.header.stamp = stamp;
  stats.header.frame_id = frame;
  stats.occupied = response.stats().occupied();
  stats.free = response.stats().free();
  stats.unknown = response.stats().unknown();
  stats.visible_unknown = response.stats().visible_unknown();
  stats.frontier_unknown = response.stats().frontier_unknown();
  stats.scans = response.stats().scans();
  stats.points = response.points();
  stats.misses = response.misses();
  stats.clouds_dropped = dropped;
  return stats;
}

}  // namespace vantage::ros_bridge
