// vantage_sim_robot: a simulated free-flyer camera over ROS topics. At each view it broadcasts
// its pose on tf2 and publishes the simulated cloud (vantage::sim's range simulator on a mesh)
// stamped alike, waits for the bridge to integrate it, reads the coverage of the true surface
// off the bridge's occupied-voxel markers, asks the bridge for the best next view and moves there.
// The loop vantage-sim runs through gRPC, run through ROS instead.
//
// C++17: Debian's ROS headers do not compile as C++20.
#include <geometry_msgs/TransformStamped.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_srvs/Trigger.h>
#include <tf2_msgs/TFMessage.h>
#include <vantage_msgs/ModelStats.h>
#include <vantage_msgs/PlanViews.h>
#include <visualization_msgs/MarkerArray.h>

#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "simulated_camera.h"

namespace vantage::ros_bridge {
namespace {

// The newest message of a topic, and a wait for one stamped `stamp`.
template <typename Message>
class Latest {
 public:
  void Set(const typename Message::ConstPtr& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = message;
    changed_.notify_all();
  }
  typename Message::ConstPtr WaitFor(const ros::Time& stamp, double timeout_s,
                                     const std::function<ros::Time(const Message&)>& stamp_of) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, std::chrono::milliseconds(int(timeout_s * 1000)),
                      [&] { return latest_ && stamp_of(*latest_) == stamp; });
    return latest_ && stamp_of(*latest_) == stamp ? latest_ : nullptr;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  typename Message::ConstPtr latest_;
};

// The nodes the master lists as subscribers of `topic`, or -1 when it cannot be asked.
int RegisteredSubscribers(const std::string& topic) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", args, result, payload, true)) return -1;
  const std::string resolved = ros::names::resolve(topic);
  XmlRpc::XmlRpcValue& subscribers = payload[1];
  for (int i = 0; i < subscribers.size(); ++i) {
    if (std::string(subscribers[i][0]) == resolved) return subscribers[i][1].size();
  }
  return 0;
}

// Until every subscriber the master knows of (at least one) is connected: a message published
// before a subscriber connects never reaches it.
bool WaitForSubscribers(const ros::Publisher& publisher, double timeout_s) {
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::WallTime::now() < give_up && ros::ok()) {
    const int registered = RegisteredSubscribers(publisher.getTopic());
    if (registered > 0 && int(publisher.getNumSubscribers()) >= registered) return true;
    ros::WallDuration(0.05).sleep();
  }
  return false;
}

sensor_msgs::PointCloud2 MakeCloud(const std::vector<float>& xyz, int width, int height,
                                   const std::string& frame, const ros::Time& stamp) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = frame;
  cloud.header.stamp = stamp;
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  modifier.setPointCloud2FieldsByString(1, "xyz");
  modifier.resize(std::size_t(width) * height);
  cloud.width = std::uint32_t(width);
  cloud.height = std::uint32_t(height);
  cloud.row_step = cloud.width * cloud.point_step;
  cloud.is_dense = false;
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
  for (std::size_t i = 0; x != x.end(); ++x, ++y, ++z, ++i) {
    *x = xyz[3 * i], *y = xyz[3 * i + 1], *z = xyz[3 * i + 2];
  }
  return cloud;
}

geometry_msgs::Transform ToTransform(const Eigen::Isometry3d& pose) {
  geometry_msgs::Transform transform;
  transform.translation.x = pose.translation().x();
  transform.translation.y = pose.translation().y();
  transform.translation.z = pose.translation().z();
  const Eigen::Quaterniond q(pose.linear());
  transform.rotation.w = q.w(), transform.rotation.x = q.x();
  transform.rotation.y = q.y(), transform.rotation.z = q.z();
  return transform;
}

Eigen::Isometry3d FromPose(const geometry_msgs::Pose& pose) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  out.linear() = Eigen::Quaterniond(pose.orientation.w, pose.orientation.x, pose.orientation.y,
                                    pose.orientation.z)
                     .normalized()
                     .toRotationMatrix();
  return out;
}

int Run(ros::NodeHandle& node, ros::NodeHandle& private_node) {
  CameraOptions options;
  private_node.param<std::string>("object", options.object, "bunny");
  private_node.param("size", options.size, 0.4);
  private_node.param<std::string>("up", options.up, "z");
  private_node.param("sensor_width", options.width, 160);
  private_node.param("sensor_height", options.height, 120);
  private_node.param("horizontal_fov_deg", options.horizontal_fov_deg, 58.0);
  private_node.param("vertical_fov_deg", options.vertical_fov_deg, 45.0);
  private_node.param("min_depth", options.min_depth, 0.1);
  private_node.param("max_depth", options.max_depth, 3.0);
  private_node.param("resolution", options.resolution, 0.01);
  int samples = 20000, views = 12;
  private_node.param("samples", samples, 20000);
  private_node.param("views", views, 12);
  options.samples = std::size_t(samples);
  double radius = 1.0, wait_s = 30.0, linger_s = 0.0;
  private_node.param("view_radius", radius, 1.0);
  // The view sphere's radius: 0 lets the planner fit it to the workspace and the camera, as
  // vantage-sim does without --radius.
  double sphere_radius = 0.0;
  private_node.param("sphere_radius", sphere_radius, 0.0);
  private_node.param("wait", wait_s, 30.0);
  // Stay up this long after the last view (a screenshot of RViz, say, before the launch ends).
  private_node.param("linger", linger_s, 0.0);
  std::string bridge, world_frame, sensor_frame, cloud_topic;
  private_node.param<std::string>("bridge", bridge, "/vantage_ros_bridge");
  private_node.param<std::string>("world_frame", world_frame, "world");
  private_node.param<std::string>("sensor_frame", sensor_frame, "vantage_sensor");
  private_node.param<std::string>("cloud_topic", cloud_topic, "cloud");

  std::string error;
  const std::unique_ptr<SimulatedCamera> camera = SimulatedCamera::Make(options, &error);
  if (!camera) {
    ROS_FATAL("vantage_sim_robot: %s", error.c_str());
    return 1;
  }
  // The bridge's session for this object: vantage-sim's workspace, sensor and resolution.
  Eigen::Vector3d min, max;
  camera->Workspace(&min, &max);
  ros::param::set(bridge + "/workspace_min", std::vector<double>{min.x(), min.y(), min.z()});
  ros::param::set(bridge + "/workspace_max", std::vector<double>{max.x(), max.y(), max.z()});
  ros::param::set(bridge + "/resolution", options.resolution);
  ros::param::set(bridge + "/sensor_width", options.width);
  ros::param::set(bridge + "/sensor_height", options.height);
  ros::param::set(bridge + "/horizontal_fov_deg", options.horizontal_fov_deg);
  ros::param::set(bridge + "/vertical_fov_deg", options.vertical_fov_deg);
  ros::param::set(bridge + "/min_depth", options.min_depth);
  ros::param::set(bridge + "/max_depth", options.max_depth);
  // vantage-sim's view sphere.
  std::map<std::string, std::string> view_sphere = {{"radius", std::to_string(sphere_radius)}};
  ros::param::set(bridge + "/synthesis", std::string("view_sphere"));
  ros::param::set(bridge + "/synthesis_params", view_sphere);
  const double reach = 2.5 * radius;
  ros::param::set(bridge + "/position_limits_min", std::vector<double>{-reach, -reach, -reach});
  ros::param::set(bridge + "/position_limits_max", std::vector<double>{reach, reach, reach});

  if (!ros::service::waitForService(bridge + "/reset", ros::Duration(wait_s))) {
    ROS_FATAL("vantage_sim_robot: the bridge's %s/reset did not come up", bridge.c_str());
    return 1;
  }
  // The server may still be starting (roslaunch starts every node at once): try for a while.
  std_srvs::Trigger reset;
  const ros::WallTime reset_by = ros::WallTime::now() + ros::WallDuration(wait_s);
  while (!ros::service::call(bridge + "/reset", reset) || !reset.response.success) {
    if (ros::WallTime::now() > reset_by || !ros::ok()) {
      ROS_FATAL("vantage_sim_robot: %s/reset failed: %s", bridge.c_str(),
                reset.response.message.c_str());
      return 1;
    }
    ros::WallDuration(0.2).sleep();
  }

  Latest<vantage_msgs::ModelStats> stats;
  Latest<visualization_msgs::MarkerArray> markers;
  ros::Subscriber stats_subscriber = node.subscribe<vantage_msgs::ModelStats>(
      bridge + "/model_stats", 10,
      [&](const vantage_msgs::ModelStats::ConstPtr& m) { stats.Set(m); });
  ros::Subscriber markers_subscriber = node.subscribe<visualization_msgs::MarkerArray>(
      bridge + "/voxel_markers", 2,
      [&](const visualization_msgs::MarkerArray::ConstPtr& m) { markers.Set(m); });
  ros::Publisher clouds = node.advertise<sensor_msgs::PointCloud2>(cloud_topic, 2);
  // tf2's own topic, published here rather than by a TransformBroadcaster, so that the wait below
  // can see the bridge's listener connect: a transform sent before that is lost.
  ros::Publisher transforms = node.advertise<tf2_msgs::TFMessage>("/tf", 10);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  if (!WaitForSubscribers(clouds, wait_s) || !WaitForSubscribers(transforms, wait_s)) {
    ROS_WARN("vantage_sim_robot: not every subscriber of %s and /tf connected within %.0f s",
             clouds.getTopic().c_str(), wait_s);
  }

  Eigen::Isometry3d pose = camera->InitialPose(radius);
  double score = 0;
  for (int view = 1; view <= views && ros::ok(); ++view) {
    const std::vector<float> scan = camera->Scan(pose);
    vantage_msgs::ModelStats::ConstPtr integrated;
    visualization_msgs::MarkerArray::ConstPtr model;
    // A cloud the bridge dropped (its transform arrived late) is sent again with a new stamp.
    const ros::WallTime view_by = ros::WallTime::now() + ros::WallDuration(wait_s);
    while (!integrated && ros::WallTime::now() < view_by && ros::ok()) {
      const ros::Time stamp = ros::Time::now();
      tf2_msgs::TFMessage message;
      message.transforms.resize(1);
      geometry_msgs::TransformStamped& transform = message.transforms.front();
      transform.header.stamp = stamp;
      transform.header.frame_id = world_frame;
      transform.child_frame_id = sensor_frame;
      transform.transform = ToTransform(pose);
      transforms.publish(message);
      clouds.publish(MakeCloud(scan, options.width, options.height, sensor_frame, stamp));
      // Long enough for a slow integration: a cloud resent after one that was only slow would
      // count twice.
      integrated = stats.WaitFor(stamp, 10.0,
                                 [](const vantage_msgs::ModelStats& m) { return m.header.stamp; });
      if (integrated) {
        model = markers.WaitFor(stamp, wait_s, [](const visualization_msgs::MarkerArray& m) {
          return m.markers.empty() ? ros::Time() : m.markers.front().header.stamp;
        });
      }
    }
    if (!integrated || !model) {
      ROS_FATAL(
          "vantage_sim_robot: the bridge did not integrate view %d within %.0f s (it needs "
          "marker_period 0 and occupied among its marker_classes)",
          view, wait_s);
      return 1;
    }
    std::vector<Eigen::Vector3d> occupied;
    for (const visualization_msgs::Marker& marker : model->markers) {
      if (marker.ns != "occupied") continue;
      for (const geometry_msgs::Point& p : marker.points) occupied.emplace_back(p.x, p.y, p.z);
    }
    const double coverage = camera->Coverage(occupied);
    std::printf(
        "view %2d/%d  at (%6.3f, %6.3f, %6.3f)  score %10.2f  coverage %5.1f %%  "
        "points %6llu\n",
        view, views, pose.translation().x(), pose.translation().y(), pose.translation().z(), score,
        100.0 * coverage, static_cast<unsigned long long>(integrated->points));
    std::fflush(stdout);
    if (view == views) {
      if (linger_s > 0) ros::WallDuration(linger_s).sleep();
      break;
    }

    vantage_msgs::PlanViews plan;
    plan.request.top_k = 1;
    if (!ros::service::call(bridge + "/plan_views", plan) || plan.response.views.empty()) {
      ROS_FATAL("vantage_sim_robot: %s/plan_views gave no view", bridge.c_str());
      return 1;
    }
    pose = FromPose(plan.response.views.front().pose.pose);
    score = plan.response.views.front().score;
  }
  return 0;
}

}  // namespace
}  // namespace vantage::ros_bridge

int main(int argc, char** argv) {
  ros::init(argc, argv, "vantage_sim_robot");
  ros::NodeHandle node, private_node("~");
  return vantage::ros_bridge::Run(node, private_node);
}
