// vantage_ros_bridge: a ROS 1 node in front of a vantage-server session. Clouds in (their sensor
// pose from tf2 at the cloud's stamp), ranked views and markers out, with a navigation map the
// path to the best view (~best_path), services for planning, scoring, a new session and saving
// the model. It is a gRPC client like any other: a server error becomes a failed service call
// carrying the status message, never a crash. The node is the wiring; its parameters
// (ros_params), conversions (ros_conversions.h, cloud_conversion) and markers (markers) are their
// own files.
//
// C++17: Debian's ROS headers do not compile as C++20.
#include <geometry_msgs/PoseArray.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <vantage_msgs/EvaluateViews.h>
#include <vantage_msgs/ModelStats.h>
#include <vantage_msgs/PlanViews.h>
#include <vantage_msgs/SaveModel.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cloud_conversion.h"
#include "markers.h"
#include "ros_conversions.h"
#include "ros_params.h"
#include "vantage_client.h"

namespace vantage::ros_bridge {
namespace {

class Bridge {
 public:
  Bridge(ros::NodeHandle node, ros::NodeHandle private_node)
      : node_(node),
        private_(private_node),
        listener_(buffer_),
        params_(ReadNodeParams(private_, ClassNames())) {
    std::string error;
    client_ = VantageClient::Make(params_.client, &error);
    if (!client_) throw std::invalid_argument("the ~tls_* parameters: " + error);

    views_ = private_.advertise<geometry_msgs::PoseArray>("views", 1, /*latch=*/true);
    view_markers_ =
        private_.advertise<visualization_msgs::MarkerArray>("view_markers", 1, /*latch=*/true);
    voxel_markers_ =
        private_.advertise<visualization_msgs::MarkerArray>("voxel_markers", 1, /*latch=*/true);
    stats_ = private_.advertise<vantage_msgs::ModelStats>("model_stats", 10, /*latch=*/true);
    best_path_ = private_.advertise<nav_msgs::Path>("best_path", 1, /*latch=*/true);
    plan_service_ = private_.advertiseService("plan_views", &Bridge::PlanService, this);
    evaluate_service_ = private_.advertiseService("evaluate_views", &Bridge::EvaluateService, this);
    reset_service_ = private_.advertiseService("reset", &Bridge::ResetService, this);
    save_service_ = private_.advertiseService("save", &Bridge::SaveService, this);
    cloud_ = node_.subscribe(params_.cloud_topic, 2, &Bridge::OnCloud, this);

    // Parameters of the wrong type stop the node; a server that is not up yet does not.
    (void)ReadSessionConfig(private_);
    std::string error_text;
    if (!EnsureSession(&error_text)) {
      ROS_WARN("vantage_ros_bridge: no session yet (%s); trying again with the next cloud or call",
               error_text.c_str());
    }
  }

 private:
  // A new session from the parameters as they are now (reset re-reads them).
  // The caller holds session_mutex_. Parameters of the wrong type throw invalid_argument.
  CallResult NewSession() {
    const v1::SessionConfig config = ReadSessionConfig(private_);
    const CallResult result = client_->CreateSession(config);
    if (result.ok) {
      std::lock_guard<std::mutex> lock(mutex_);
      sensor_ = config.sensor();
      navigation_ = config.navigation().enabled();
      last_markers_ = ros::WallTime();
      ROS_INFO("vantage_ros_bridge: session %s", client_->session_id().c_str());
    }
    return result;
  }

  bool Navigation() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return navigation_;
  }

  v1::SensorConfig CurrentSensor() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return sensor_;
  }

  // A session, made now if there is none (at start the server may not have been up, or it lost
  // the session). Check and creation under one lock, so two threads never make two.
  bool EnsureSession(std::string* error) {
    std::lock_guard<std::mutex> lock(session_mutex_);
    if (client_->has_session()) return true;
    try {
      const CallResult created = NewSession();
      if (!created.ok) *error = created.message;
      return created.ok;
    } catch (const std::invalid_argument& bad) {
      *error = bad.what();
      return false;
    }
  }

  // A failed call's message; a session the server no longer has is made anew by the next call.
  std::string Explain(const CallResult& result) const {
    if (!result.session_lost) return result.message;
    return result.message +
           " (the server has lost the session, and its model with it; the next "
           "cloud or call makes a new one)";
  }

  void OnCloud(const sensor_msgs::PointCloud2ConstPtr& cloud) {
    // roscpp does not catch what a subscription callback throws: nothing may escape.
    try {
      Integrate(*cloud);
    } catch (const std::exception& error) {
      ROS_WARN_THROTTLE(5.0, "vantage_ros_bridge: dropping a cloud: %s", error.what());
    }
  }

  // The sensor's pose at the cloud's stamp, or false (the cloud is dropped with a warning).
  bool SensorPose(const sensor_msgs::PointCloud2& cloud, v1::Pose* pose) {
    try {
      const geometry_msgs::TransformStamped sensor_in_world =
          buffer_.lookupTransform(params_.world_frame, cloud.header.frame_id, cloud.header.stamp,
                                  ros::Duration(params_.tf_timeout_s));
      *pose = FromRos(sensor_in_world.transform);
      return true;
    } catch (const tf2::TransformException& exception) {
      ROS_WARN_THROTTLE(5.0,
                        "vantage_ros_bridge: dropping a cloud in '%s': no transform to '%s' at "
                        "its stamp within %.2f s (%s)",
                        cloud.header.frame_id.c_str(), params_.world_frame.c_str(),
                        params_.tf_timeout_s, exception.what());
      return false;
    }
  }

  void Integrate(const sensor_msgs::PointCloud2& cloud) {
    const CloudBytes bytes = CloudBytesOf(cloud);
    CloudLayout layout;
    if (const std::string bad = CheckCloud(bytes, &layout); !bad.empty()) {
      ROS_WARN_THROTTLE(5.0, "vantage_ros_bridge: dropping a cloud in '%s': %s",
                        cloud.header.frame_id.c_str(), bad.c_str());
      ++dropped_;
      return;
    }
    std::string error;
    if (!EnsureSession(&error)) {
      ROS_WARN_THROTTLE(5.0, "vantage_ros_bridge: dropping a cloud: %s", error.c_str());
      return;
    }
    v1::IntegrateScanRequest request;
    request.set_frame(v1::FRAME_SENSOR);
    if (!SensorPose(cloud, request.mutable_sensor_pose())) {
      ++dropped_;
      return;
    }
    std::uint64_t ignored = 0;
    ConvertCloud(bytes, layout, CurrentSensor(), &request, &ignored);
    if (ignored > 0) {
      ROS_WARN_THROTTLE(30.0,
                        "vantage_ros_bridge: %llu NaN points of a %ux%u cloud ignored: only an "
                        "organized cloud of the sensor's size gives their rays",
                        static_cast<unsigned long long>(ignored), cloud.width, cloud.height);
    }
    v1::IntegrateScanResponse response;
    const CallResult result = client_->Integrate(request, &response);
    if (!result.ok) {
      ROS_WARN_THROTTLE(5.0, "vantage_ros_bridge: a cloud was not integrated: %s",
                        Explain(result).c_str());
      return;
    }
    for (const v1::ScanWarning& warning : response.warnings()) {
      // What looks like a mistake (a frame, a unit, a quaternion's order): said, not refused.
      ROS_WARN_THROTTLE(10.0, "vantage_ros_bridge: the server warns of a cloud: %s",
                        warning.message().c_str());
    }
    stats_.publish(ToRos(response, params_.world_frame, cloud.header.stamp, dropped_));
    if (MarkersDue()) PublishVoxelMarkers(cloud.header.stamp);
    if (params_.auto_plan) AutoPlan(cloud.header.stamp);
  }

  bool MarkersDue() {
    const ros::WallTime now = ros::WallTime::now();
    std::lock_guard<std::mutex> lock(mutex_);
    const bool due = params_.marker_period_s <= 0 || last_markers_.isZero() ||
                     (now - last_markers_).toSec() >= params_.marker_period_s;
    if (due) last_markers_ = now;
    return due;
  }

  // A plan after the cloud stamped `stamp`, from ~robot_frame's pose at that stamp.
  void AutoPlan(const ros::Time& stamp) {
    vantage_msgs::PlanViews::Request plan_request;
    vantage_msgs::PlanViews::Response plan_response;
    const CallResult planned = Plan(plan_request, stamp, &plan_response);
    if (!planned.ok) {
      ROS_WARN_THROTTLE(5.0, "vantage_ros_bridge: planning after a cloud failed: %s",
                        planned.message.c_str());
    }
  }

  // One CUBE_LIST per class, in the world frame, stamped with the cloud that made the model so.
  void PublishVoxelMarkers(const ros::Time& stamp) {
    visualization_msgs::MarkerArray markers;
    for (const std::string& name : params_.marker_classes) {
      v1::GetVoxelsRequest request;
      request.add_classes(ClassStyles().at(name).voxel_class);
      std::vector<v1::VoxelBatch> batches;
      const CallResult result = client_->Voxels(request, &batches);
      if (!result.ok) {
        ROS_WARN_THROTTLE(5.0, "vantage_ros_bridge: no voxel markers: %s", result.message.c_str());
        return;
      }
      std::string error;
      markers.markers.push_back(VoxelMarker(name, batches, params_.world_frame, stamp, &error));
      if (!error.empty()) {
        ROS_WARN_THROTTLE(5.0, "vantage_ros_bridge: voxel markers of %s: %s", name.c_str(),
                          error.c_str());
      }
    }
    voxel_markers_.publish(markers);
  }

  // Where the robot's body is for a plan: the call's pose, else ~robot_frame's on tf at `stamp`
  // (zero: the latest), else none.
  CallResult CurrentRobotPose(const geometry_msgs::PoseStamped& given, const ros::Time& stamp,
                              std::optional<v1::Pose>* pose) {
    const geometry_msgs::Quaternion& q = given.pose.orientation;
    if (q.w != 0 || q.x != 0 || q.y != 0 || q.z != 0) {
      const std::string& frame = given.header.frame_id;
      if (!frame.empty() && frame != params_.world_frame) {
        return {false, "current_robot_pose is in '" + frame + "'; give it in '" +
                           params_.world_frame + "'"};
      }
      *pose = FromRos(given.pose);
      return {};
    }
    if (params_.robot_frame.empty()) return {};
    try {
      *pose = FromRos(buffer_
                          .lookupTransform(params_.world_frame, params_.robot_frame, stamp,
                                           ros::Duration(params_.tf_timeout_s))
                          .transform);
      return {};
    } catch (const tf2::TransformException& exception) {
      return {false, "no transform from ~robot_frame '" + params_.robot_frame + "' to '" +
                         params_.world_frame + "' within " + std::to_string(params_.tf_timeout_s) +
                         " s: " + exception.what()};
    }
  }

  // The plan's request: the call's and the node's settings, and where the robot is. Paths only
  // with a navigation map and a start, unless the call asks for them (the server says why not).
  CallResult PlanRequest(const vantage_msgs::PlanViews::Request& in, const ros::Time& tf_stamp,
                         v1::PlanViewsRequest* request) {
    try {
      *request = ReadPlanRequest(private_, in);
    } catch (const std::invalid_argument& bad) {
      return {false, bad.what()};
    }
    std::optional<v1::Pose> start;
    if (const CallResult found = CurrentRobotPose(in.current_robot_pose, tf_stamp, &start);
        !found.ok) {
      return found;
    }
    if (start) *request->mutable_current_robot_pose() = *start;
    if (in.paths == 0 && (!start || !Navigation())) request->set_paths(0);
    return {};
  }

  CallResult Plan(const vantage_msgs::PlanViews::Request& in, const ros::Time& tf_stamp,
                  vantage_msgs::PlanViews::Response* out) {
    std::string error;
    if (!EnsureSession(&error)) return {false, error};
    v1::PlanViewsRequest request;
    if (const CallResult made = PlanRequest(in, tf_stamp, &request); !made.ok) return made;
    v1::PlanViewsResponse response;
    const CallResult result = client_->Plan(request, &response);
    if (!result.ok) return {false, Explain(result), result.session_lost};
    const ros::Time stamp = ros::Time::now();
    for (const v1::ScoredView& view : response.views()) {
      out->views.push_back(ToRos(view, params_.world_frame, stamp));
    }
    out->visiting_order.assign(response.visiting_order().begin(), response.visiting_order().end());
    out->candidates = response.candidates();
    out->feasible = response.feasible();
    out->unreachable = std::uint32_t(response.unreachable_size());
    out->stop_suggested = response.stop().stop();
    out->stop_reason = response.stop().detail();
    PublishPlan(request, response, *out, stamp);
    return {};
  }

  // The ranked views, their frustums and the best view's path (empty when it has none).
  void PublishPlan(const v1::PlanViewsRequest& request, const v1::PlanViewsResponse& response,
                   const vantage_msgs::PlanViews::Response& out, const ros::Time& stamp) {
    geometry_msgs::PoseArray poses;
    poses.header.frame_id = params_.world_frame;
    poses.header.stamp = stamp;
    for (const vantage_msgs::ScoredView& view : out.views) poses.poses.push_back(view.pose.pose);
    views_.publish(poses);
    view_markers_.publish(ViewMarkers(response, CurrentSensor(), params_.world_frame, stamp));
    nav_msgs::Path best;
    best.header.frame_id = params_.world_frame;
    best.header.stamp = stamp;
    if (!out.views.empty()) best = out.views.front().path;
    if (request.paths() > 0 && !out.views.empty() && best.poses.empty()) {
      ROS_WARN_THROTTLE(5.0, "vantage_ros_bridge: no path to the best view: %s",
                        out.views.front().path_error.c_str());
    }
    best_path_.publish(best);
  }

  bool PlanService(vantage_msgs::PlanViews::Request& request,
                   vantage_msgs::PlanViews::Response& response) {
    // The latest robot_frame pose on tf: the robot is where it is now.
    const CallResult result = Plan(request, ros::Time(0), &response);
    // roscpp sends an exception's text to the caller as the failed call's message.
    if (!result.ok) throw std::runtime_error(result.message);
    return true;
  }

  bool EvaluateService(vantage_msgs::EvaluateViews::Request& in,
                       vantage_msgs::EvaluateViews::Response& out) {
    std::string error;
    if (!EnsureSession(&error)) throw std::runtime_error(error);
    v1::EvaluateViewsRequest request;
    for (std::size_t i = 0; i < in.poses.size(); ++i) {
      const std::string& frame = in.poses[i].header.frame_id;
      if (!frame.empty() && frame != params_.world_frame) {
        throw std::runtime_error("poses[" + std::to_string(i) + "] is in '" + frame +
                                 "'; give poses in '" + params_.world_frame + "'");
      }
      *request.add_sensor_poses() = FromRos(in.poses[i].pose);
    }
    request.mutable_metric()->set_name(
        in.metric.empty() ? private_.param<std::string>("metric", "vuv") : in.metric);
    try {
      AddParams(in.metric_params, "metric_params", request.mutable_metric());
    } catch (const std::invalid_argument& bad) {
      throw std::runtime_error(bad.what());
    }
    v1::EvaluateViewsResponse response;
    const CallResult result = client_->Evaluate(request, &response);
    if (!result.ok) throw std::runtime_error(Explain(result));
    const ros::Time stamp = ros::Time::now();
    for (const v1::ScoredView& view : response.views()) {
      out.views.push_back(ToRos(view, params_.world_frame, stamp));
    }
    return true;
  }

  bool ResetService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
    std::lock_guard<std::mutex> lock(session_mutex_);
    CallResult result;
    try {
      result = NewSession();
    } catch (const std::invalid_argument& bad) {
      result = {false, bad.what()};
    }
    response.success = result.ok;
    response.message = result.ok ? "session " + client_->session_id() : result.message;
    if (result.ok) {
      // Nothing of the old model stays on the latched topics.
      geometry_msgs::PoseArray none;
      none.header.frame_id = params_.world_frame;
      views_.publish(none);
      view_markers_.publish(ClearMarkers(params_.world_frame));
      voxel_markers_.publish(ClearMarkers(params_.world_frame));
      nav_msgs::Path no_path;
      no_path.header.frame_id = params_.world_frame;
      best_path_.publish(no_path);
    }
    return true;
  }

  bool SaveService(vantage_msgs::SaveModel::Request& request,
                   vantage_msgs::SaveModel::Response& response) {
    std::string error;
    if (request.path.empty()) {
      response.success = false;
      response.message = "path is empty";
    } else if (!EnsureSession(&error)) {
      response.success = false;
      response.message = error;
    } else {
      const CallResult result = client_->Export(request.path);
      response.success = result.ok;
      response.message = result.ok ? "saved " + request.path : Explain(result);
    }
    return true;
  }

  ros::NodeHandle node_;
  ros::NodeHandle private_;
  tf2_ros::Buffer buffer_;
  tf2_ros::TransformListener listener_;
  const NodeParams params_;
  std::unique_ptr<VantageClient> client_;
  std::mutex session_mutex_;  // one session made at a time (a cloud, a call or a reset)
  mutable std::mutex mutex_;  // guards sensor_, navigation_ and last_markers_
  v1::SensorConfig sensor_;
  bool navigation_ = false;  // the session has a navigation map
  ros::WallTime last_markers_;
  std::atomic<std::uint64_t> dropped_{0};
  ros::Publisher views_, view_markers_, voxel_markers_, stats_, best_path_;
  ros::ServiceServer plan_service_, evaluate_service_, reset_service_, save_service_;
  ros::Subscriber cloud_;
};

}  // namespace
}  // namespace vantage::ros_bridge

int main(int argc, char** argv) {
  ros::init(argc, argv, "vantage_ros_bridge");
  ros::NodeHandle node, private_node("~");
  try {
    vantage::ros_bridge::Bridge bridge(node, private_node);
    // Clouds and service calls on their own threads: a plan through ~plan_views does not hold up
    // the next cloud (with ~auto_plan the plan runs in the cloud's callback, and it does).
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& error) {
    ROS_FATAL("vantage_ros_bridge: %s", error.what());
    return 1;
  }
  return 0;
}
