// vantage_ros_bridge: a ROS 1 node in front of a vantage-server session. Clouds in (their sensor
// pose from tf2 at the cloud's stamp), ranked views and markers out, services for planning,
// scoring, a new session and saving the model. It is a gRPC client like any other: a server
// error becomes a failed service call carrying the status message, never a crash.
//
// C++17: Debian's ROS headers do not compile as C++20.
#include <geometry_msgs/PoseArray.h>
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
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "vantage_client.h"

namespace vantage::ros_bridge {
namespace {

namespace v1 = ::vantage::v1;

// Parameters read strictly: a value of the wrong type is an error naming it, not the default.
double NumberOf(const XmlRpc::XmlRpcValue& value, const std::string& name) {
  if (value.getType() == XmlRpc::XmlRpcValue::TypeInt) return int(value);
  if (value.getType() == XmlRpc::XmlRpcValue::TypeDouble) return double(value);
  throw std::invalid_argument("parameter ~" + name + " must be a number");
}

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

std::vector<double> Vector3Param(const ros::NodeHandle& node, const std::string& name,
                                 const std::vector<double>& fallback) {
  XmlRpc::XmlRpcValue value;
  if (!node.getParam(name, value)) return fallback;
  if (value.getType() != XmlRpc::XmlRpcValue::TypeArray || value.size() != 3) {
    throw std::invalid_argument("parameter ~" + name + " must be a list of 3 numbers");
  }
  return {NumberOf(value[0], name), NumberOf(value[1], name), NumberOf(value[2], name)};
}

// A dict parameter of strategy parameters: strings, numbers and booleans, as the text the service
// takes ({count: 32} and {count: "32"} alike).
std::map<std::string, std::string> StrategyParams(const ros::NodeHandle& node,
                                                  const std::string& name) {
  std::map<std::string, std::string> params;
  XmlRpc::XmlRpcValue value;
  if (!node.getParam(name, value)) return params;
  if (value.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
    throw std::invalid_argument("parameter ~" + name + " must be a dict of key: value");
  }
  for (auto& [key, item] : value) {
    switch (item.getType()) {
      case XmlRpc::XmlRpcValue::TypeString:
        params[key] = std::string(item);
        break;
      case XmlRpc::XmlRpcValue::TypeInt:
        params[key] = std::to_string(int(item));
        break;
      case XmlRpc::XmlRpcValue::TypeDouble: {
        std::ostringstream text;
        text.precision(17);
        text << double(item);
        params[key] = text.str();
        break;
      }
      case XmlRpc::XmlRpcValue::TypeBoolean:
        params[key] = bool(item) ? "true" : "false";
        break;
      default:
        throw std::invalid_argument("parameter ~" + name + "/" + key +
                                    " must be a string, a number or a boolean");
    }
  }
  return params;
}

void SetVec3(const std::vector<double>& value, v1::Vec3* proto) {
  proto->set_x(value[0]);
  proto->set_y(value[1]);
  proto->set_z(value[2]);
}

// "key=value" strings into a strategy's parameters; a string without '=' is an error.
void AddParams(const std::vector<std::string>& pairs, const char* field, v1::Strategy* strategy) {
  for (const std::string& pair : pairs) {
    const std::size_t equals = pair.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw std::invalid_argument(std::string(field) + ": '" + pair + "' is not key=value");
    }
    (*strategy->mutable_params())[pair.substr(0, equals)] = pair.substr(equals + 1);
  }
}

geometry_msgs::Pose ToRos(const v1::Pose& pose) {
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

v1::Pose FromRos(const geometry_msgs::Pose& pose) {
  v1::Pose out;
  out.mutable_position()->set_x(pose.position.x);
  out.mutable_position()->set_y(pose.position.y);
  out.mutable_position()->set_z(pose.position.z);
  out.mutable_orientation()->set_w(pose.orientation.w);
  out.mutable_orientation()->set_x(pose.orientation.x);
  out.mutable_orientation()->set_y(pose.orientation.y);
  out.mutable_orientation()->set_z(pose.orientation.z);
  return out;
}

v1::Pose FromTransform(const geometry_msgs::Transform& transform) {
  v1::Pose out;
  out.mutable_position()->set_x(transform.translation.x);
  out.mutable_position()->set_y(transform.translation.y);
  out.mutable_position()->set_z(transform.translation.z);
  out.mutable_orientation()->set_w(transform.rotation.w);
  out.mutable_orientation()->set_x(transform.rotation.x);
  out.mutable_orientation()->set_y(transform.rotation.y);
  out.mutable_orientation()->set_z(transform.rotation.z);
  return out;
}

// Where x, y and z are in each point of a cloud, once its layout is checked: FLOAT32 fields
// inside the point, rows of row_step bytes, data that holds them all, little-endian.
struct CloudLayout {
  std::uint32_t x = 0, y = 0, z = 0;
};

std::string CheckCloud(const sensor_msgs::PointCloud2& cloud, CloudLayout* layout) {
  std::uint32_t* offsets[3] = {&layout->x, &layout->y, &layout->z};
  const char* names[3] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    bool found = false;
    for (const sensor_msgs::PointField& field : cloud.fields) {
      if (field.name != names[axis]) continue;
      if (field.datatype != sensor_msgs::PointField::FLOAT32) {
        return std::string("field ") + names[axis] + " is not FLOAT32";
      }
      if (std::uint64_t(field.offset) + 4 > cloud.point_step) {
        return std::string("field ") + names[axis] + " lies beyond point_step";
      }
      *offsets[axis] = field.offset;
      found = true;
    }
    if (!found) return std::string("it has no field ") + names[axis];
  }
  if (cloud.is_bigendian) return "it is big-endian";
  if (std::uint64_t(cloud.row_step) < std::uint64_t(cloud.width) * cloud.point_step) {
    return "row_step is below width * point_step";
  }
  if (cloud.data.size() < std::uint64_t(cloud.row_step) * cloud.height) {
    return "data is shorter than row_step * height";
  }
  return "";
}

void AppendFloats(float x, float y, float z, std::string* bytes) {
  const float values[3] = {x, y, z};
  bytes->append(reinterpret_cast<const char*>(values), sizeof(values));  // little-endian host
}

// The paper's colours: occupied blue, unknown yellow, visible unknown pink, frontier red.
struct ClassStyle {
  v1::VoxelClass voxel_class;
  float r, g, b, a;
};
const std::map<std::string, ClassStyle>& ClassStyles() {
  static const std::map<std::string, ClassStyle> styles = {
      {"occupied", {v1::VOXEL_CLASS_OCCUPIED, 0.1f, 0.3f, 0.9f, 1.0f}},
      {"unknown", {v1::VOXEL_CLASS_UNKNOWN, 1.0f, 0.9f, 0.1f, 0.15f}},
      {"visible_unknown", {v1::VOXEL_CLASS_VISIBLE_UNKNOWN, 1.0f, 0.4f, 0.8f, 0.6f}},
      {"frontier", {v1::VOXEL_CLASS_FRONTIER_UNKNOWN, 0.9f, 0.1f, 0.1f, 0.9f}},
  };
  return styles;
}

class Bridge {
 public:
  Bridge(ros::NodeHandle node, ros::NodeHandle private_node)
      : node_(node), private_(private_node), listener_(buffer_) {
    ClientOptions options;
    private_.param<std::string>("server", options.address, "127.0.0.1:50051");
    private_.param<std::string>("tls_ca", options.tls_ca, "");
    private_.param<std::string>("tls_cert", options.tls_cert, "");
    private_.param<std::string>("tls_key", options.tls_key, "");
    options.timeout_s = NumberParam(private_, "timeout", 30.0);
    if (!(options.timeout_s > 0)) throw std::invalid_argument("parameter ~timeout must be > 0");
    std::string token_file;
    private_.param<std::string>("token_file", token_file, "");
    if (!token_file.empty()) {
      std::ifstream file(token_file);
      if (!file || !std::getline(file, options.token) || options.token.empty()) {
        throw std::invalid_argument("~token_file " + token_file +
                                    " cannot be read, or its first line is empty");
      }
    } else if (const char* token = std::getenv("VANTAGE_TOKEN"); token != nullptr) {
      options.token = token;
    }
    std::string error;
    client_ = VantageClient::Make(options, &error);
    if (!client_) throw std::invalid_argument("the ~tls_* parameters: " + error);

    private_.param<std::string>("world_frame", world_frame_, "world");
    tf_timeout_s_ = NumberParam(private_, "tf_timeout", 0.5);
    private_.param("auto_plan", auto_plan_, false);
    marker_period_s_ = NumberParam(private_, "marker_period", 1.0);
    std::vector<std::string> classes = {"occupied", "visible_unknown", "frontier"};
    private_.getParam("marker_classes", classes);
    for (const std::string& name : classes) {
      if (!ClassStyles().count(name)) {
        throw std::invalid_argument("~marker_classes: '" + name +
                                    "' is not occupied, unknown, visible_unknown or frontier");
      }
    }
    marker_classes_ = classes;
    std::string cloud_topic;
    private_.param<std::string>("cloud_topic", cloud_topic, "cloud");

    views_ = private_.advertise<geometry_msgs::PoseArray>("views", 1, /*latch=*/true);
    view_markers_ =
        private_.advertise<visualization_msgs::MarkerArray>("view_markers", 1, /*latch=*/true);
    voxel_markers_ =
        private_.advertise<visualization_msgs::MarkerArray>("voxel_markers", 1, /*latch=*/true);
    stats_ = private_.advertise<vantage_msgs::ModelStats>("model_stats", 10, /*latch=*/true);
    plan_service_ = private_.advertiseService("plan_views", &Bridge::PlanService, this);
    evaluate_service_ = private_.advertiseService("evaluate_views", &Bridge::EvaluateService, this);
    reset_service_ = private_.advertiseService("reset", &Bridge::ResetService, this);
    save_service_ = private_.advertiseService("save", &Bridge::SaveService, this);
    cloud_ = node_.subscribe(cloud_topic, 2, &Bridge::OnCloud, this);

    // Parameters of the wrong type stop the node; a server that is not up yet does not.
    v1::SessionConfig checked;
    SessionConfigFromParameters(&checked);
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
    v1::SessionConfig config;
    SessionConfigFromParameters(&config);
    const CallResult result = client_->CreateSession(config);
    if (result.ok) {
      std::lock_guard<std::mutex> lock(mutex_);
      sensor_ = config.sensor();
      last_markers_ = ros::WallTime();
      ROS_INFO("vantage_ros_bridge: session %s", client_->session_id().c_str());
    }
    return result;
  }

  // The session's configuration from the parameters as they are now.
  void SessionConfigFromParameters(v1::SessionConfig* out) const {
    v1::SessionConfig& config = *out;
    v1::ModelConfig* model = config.mutable_model();
    model->set_resolution(NumberParam(private_, "resolution", 0.01));
    SetVec3(Vector3Param(private_, "workspace_min", {-0.3, -0.3, -0.3}),
            model->mutable_workspace()->mutable_min());
    SetVec3(Vector3Param(private_, "workspace_max", {0.3, 0.3, 0.3}),
            model->mutable_workspace()->mutable_max());
    v1::SensorConfig* sensor = config.mutable_sensor();
    sensor->set_width(IntParam(private_, "sensor_width", 160));
    sensor->set_height(IntParam(private_, "sensor_height", 120));
    sensor->set_horizontal_fov_deg(NumberParam(private_, "horizontal_fov_deg", 58.0));
    sensor->set_vertical_fov_deg(NumberParam(private_, "vertical_fov_deg", 45.0));
    sensor->set_min_depth(NumberParam(private_, "min_depth", 0.1));
    sensor->set_max_depth(NumberParam(private_, "max_depth", 3.0));
    v1::RobotConfig* robot = config.mutable_robot();
    SetVec3(Vector3Param(private_, "position_limits_min", {-3, -3, -3}),
            robot->mutable_position_limits()->mutable_min());
    SetVec3(Vector3Param(private_, "position_limits_max", {3, 3, 3}),
            robot->mutable_position_limits()->mutable_max());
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

  void Integrate(const sensor_msgs::PointCloud2& cloud) {
    CloudLayout layout;
    if (const std::string bad = CheckCloud(cloud, &layout); !bad.empty()) {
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
    geometry_msgs::TransformStamped sensor_in_world;
    try {
      sensor_in_world = buffer_.lookupTransform(world_frame_, cloud.header.frame_id,
                                                cloud.header.stamp, ros::Duration(tf_timeout_s_));
    } catch (const tf2::TransformException& exception) {
      ROS_WARN_THROTTLE(5.0,
                        "vantage_ros_bridge: dropping a cloud in '%s': no transform to '%s' at "
                        "its stamp within %.2f s (%s)",
                        cloud.header.frame_id.c_str(), world_frame_.c_str(), tf_timeout_s_,
                        exception.what());
      ++dropped_;
      return;
    }
    v1::IntegrateScanRequest request;
    request.set_frame(v1::FRAME_SENSOR);
    *request.mutable_sensor_pose() = FromTransform(sensor_in_world.transform);
    std::uint64_t ignored = 0;
    ConvertCloud(cloud, layout, &request, &ignored);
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
    PublishStats(cloud.header.stamp, response);
    const ros::WallTime now = ros::WallTime::now();
    bool markers_due = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      markers_due = marker_period_s_ <= 0 || last_markers_.isZero() ||
                    (now - last_markers_).toSec() >= marker_period_s_;
      if (markers_due) last_markers_ = now;
    }
    if (markers_due) PublishVoxelMarkers(cloud.header.stamp);
    if (auto_plan_) {
      vantage_msgs::PlanViews::Request plan_request;
      vantage_msgs::PlanViews::Response plan_response;
      const CallResult planned = Plan(plan_request, &plan_response);
      if (!planned.ok) {
        ROS_WARN_THROTTLE(5.0, "vantage_ros_bridge: planning after a cloud failed: %s",
                          planned.message.c_str());
      }
    }
  }

  // Finite points are hits; a NaN point of an organized cloud of the sensor's size is its pixel's
  // ray without a return, which clears free space out to the max depth.
  void ConvertCloud(const sensor_msgs::PointCloud2& cloud, const CloudLayout& layout,
                    v1::IntegrateScanRequest* request, std::uint64_t* ignored) const {
    v1::SensorConfig sensor;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      sensor = sensor_;
    }
    const bool pixels = cloud.height > 1 && int(cloud.width) == sensor.width() &&
                        int(cloud.height) == sensor.height();
    const double deg = M_PI / 180.0;
    const double focal_x = 0.5 * sensor.width() / std::tan(0.5 * sensor.horizontal_fov_deg() * deg);
    const double focal_y = 0.5 * sensor.height() / std::tan(0.5 * sensor.vertical_fov_deg() * deg);
    std::string* points = request->mutable_points();
    std::string* misses = request->mutable_miss_directions();
    points->reserve(std::size_t(cloud.width) * cloud.height * 12);
    const auto read = [&](const std::uint8_t* point, std::uint32_t offset) {
      float value;
      std::memcpy(&value, point + offset, sizeof(value));
      return value;
    };
    // Row by row, as vantage::Sensor orders its rays: pixel (u, v) is ray v * width + u.
    for (std::uint32_t v = 0; v < cloud.height; ++v) {
      const std::uint8_t* row = cloud.data.data() + std::size_t(v) * cloud.row_step;
      for (std::uint32_t u = 0; u < cloud.width; ++u) {
        const std::uint8_t* point = row + std::size_t(u) * cloud.point_step;
        const float x = read(point, layout.x), y = read(point, layout.y), z = read(point, layout.z);
        if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) {
          AppendFloats(x, y, z, points);
        } else if (pixels) {
          const double dx = (u + 0.5 - 0.5 * sensor.width()) / focal_x;
          const double dy = (v + 0.5 - 0.5 * sensor.height()) / focal_y;
          const double norm = std::sqrt(dx * dx + dy * dy + 1);
          AppendFloats(float(dx / norm), float(dy / norm), float(1 / norm), misses);
        } else {
          ++*ignored;
        }
      }
    }
  }

  void PublishStats(const ros::Time& stamp, const v1::IntegrateScanResponse& response) {
    vantage_msgs::ModelStats stats;
    stats.header.stamp = stamp;
    stats.header.frame_id = world_frame_;
    stats.occupied = response.stats().occupied();
    stats.free = response.stats().free();
    stats.unknown = response.stats().unknown();
    stats.visible_unknown = response.stats().visible_unknown();
    stats.frontier_unknown = response.stats().frontier_unknown();
    stats.scans = response.stats().scans();
    stats.points = response.points();
    stats.misses = response.misses();
    stats.clouds_dropped = dropped_;
    stats_.publish(stats);
  }

  // One CUBE_LIST per class, in the world frame, stamped with the cloud that made the model so.
  void PublishVoxelMarkers(const ros::Time& stamp) {
    visualization_msgs::MarkerArray markers;
    for (const std::string& name : marker_classes_) {
      const ClassStyle& style = ClassStyles().at(name);
      v1::GetVoxelsRequest request;
      request.add_classes(style.voxel_class);
      std::vector<v1::VoxelBatch> batches;
      const CallResult result = client_->Voxels(request, &batches);
      if (!result.ok) {
        ROS_WARN_THROTTLE(5.0, "vantage_ros_bridge: no voxel markers: %s", result.message.c_str());
        return;
      }
      visualization_msgs::Marker marker;
      marker.header.frame_id = world_frame_;
      marker.header.stamp = stamp;
      marker.ns = name;
      marker.id = 0;
      marker.type = visualization_msgs::Marker::CUBE_LIST;
      marker.action = visualization_msgs::Marker::ADD;
      marker.pose.orientation.w = 1.0;
      marker.color.r = style.r, marker.color.g = style.g, marker.color.b = style.b;
      marker.color.a = style.a;
      for (const v1::VoxelBatch& batch : batches) {
        marker.scale.x = marker.scale.y = marker.scale.z = batch.resolution();
        const std::string& centers = batch.centers();
        for (std::size_t offset = 0; offset + 12 <= centers.size(); offset += 12) {
          float xyz[3];
          std::memcpy(xyz, centers.data() + offset, sizeof(xyz));
          geometry_msgs::Point point;
          point.x = xyz[0], point.y = xyz[1], point.z = xyz[2];
          marker.points.push_back(point);
        }
      }
      if (marker.scale.x == 0) marker.scale.x = marker.scale.y = marker.scale.z = 0.01;
      markers.markers.push_back(std::move(marker));
    }
    voxel_markers_.publish(markers);
  }

  vantage_msgs::ScoredView ToRos(const v1::ScoredView& view, const ros::Time& stamp) const {
    vantage_msgs::ScoredView out;
    out.pose.header.frame_id = world_frame_;
    out.pose.header.stamp = stamp;
    out.pose.pose = ros_bridge::ToRos(view.sensor_pose());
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
    return out;
  }

  CallResult Plan(const vantage_msgs::PlanViews::Request& in,
                  vantage_msgs::PlanViews::Response* out) {
    std::string error;
    if (!EnsureSession(&error)) return {false, error};
    v1::PlanViewsRequest request;
    const std::string synthesis = in.synthesis.empty()
                                      ? private_.param<std::string>("synthesis", "view_sphere")
                                      : in.synthesis;
    const std::string metric =
        in.metric.empty() ? private_.param<std::string>("metric", "fig") : in.metric;
    request.mutable_synthesis()->set_name(synthesis);
    request.mutable_metric()->set_name(metric);
    // The node's parameters for its default strategies, then the call's.
    try {
      if (in.synthesis.empty()) {
        for (const auto& [key, value] : StrategyParams(private_, "synthesis_params")) {
          (*request.mutable_synthesis()->mutable_params())[key] = value;
        }
      }
      if (in.metric.empty()) {
        for (const auto& [key, value] : StrategyParams(private_, "metric_params")) {
          (*request.mutable_metric()->mutable_params())[key] = value;
        }
      }
      AddParams(in.synthesis_params, "synthesis_params", request.mutable_synthesis());
      AddParams(in.metric_params, "metric_params", request.mutable_metric());
      request.set_top_k(in.top_k > 0 ? int(in.top_k) : IntParam(private_, "top_k", 10));
      // When to suggest stopping (0: never), the registration overlap, the engine.
      v1::StopCriteria* stop = request.mutable_stop_criteria();
      stop->set_min_information(NumberParam(private_, "stop_min_information", 0.0));
      stop->set_min_relative_information(
          NumberParam(private_, "stop_min_relative_information", 0.0));
      stop->set_max_scans(std::uint32_t(IntParam(private_, "stop_max_scans", 0)));
      request.set_min_overlap(NumberParam(private_, "min_overlap", 0.0));
      const std::string engine = private_.param<std::string>("engine", "");
      if (engine == "reference") {
        request.set_engine(v1::ENGINE_REFERENCE);
      } else if (engine == "fast") {
        request.set_engine(v1::ENGINE_FAST);
      } else if (!engine.empty()) {
        return {false, "parameter ~engine must be reference or fast, got " + engine};
      }
    } catch (const std::invalid_argument& bad) {
      return {false, bad.what()};
    }
    if (in.greedy_set) request.set_selection(v1::SELECTION_GREEDY_SET);
    v1::PlanViewsResponse response;
    const CallResult result = client_->Plan(request, &response);
    if (!result.ok) return {false, Explain(result), result.session_lost};
    const ros::Time stamp = ros::Time::now();
    geometry_msgs::PoseArray poses;
    poses.header.frame_id = world_frame_;
    poses.header.stamp = stamp;
    for (const v1::ScoredView& view : response.views()) {
      out->views.push_back(ToRos(view, stamp));
      poses.poses.push_back(out->views.back().pose.pose);
    }
    out->visiting_order.assign(response.visiting_order().begin(), response.visiting_order().end());
    out->candidates = response.candidates();
    out->feasible = response.feasible();
    out->stop_suggested = response.stop().stop();
    out->stop_reason = response.stop().detail();
    views_.publish(poses);
    PublishViewMarkers(response, stamp);
    return {};
  }

  // Each view as a frustum (lines from the sensor to the corners of its image at 0.1 m), coloured
  // from red (the best) to blue (the worst), the best drawn thicker.
  void PublishViewMarkers(const v1::PlanViewsResponse& response, const ros::Time& stamp) {
    visualization_msgs::MarkerArray markers;
    visualization_msgs::Marker clear;
    clear.action = visualization_msgs::Marker::DELETEALL;
    clear.header.frame_id = world_frame_;
    markers.markers.push_back(clear);
    v1::SensorConfig sensor;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      sensor = sensor_;
    }
    const double depth = 0.1;
    const double half_w = depth * std::tan(0.5 * sensor.horizontal_fov_deg() * M_PI / 180);
    const double half_h = depth * std::tan(0.5 * sensor.vertical_fov_deg() * M_PI / 180);
    const double best = response.views_size() ? response.views(0).score() : 0;
    const double worst =
        response.views_size() ? response.views(response.views_size() - 1).score() : 0;
    for (int i = 0; i < response.views_size(); ++i) {
      const v1::ScoredView& view = response.views(i);
      visualization_msgs::Marker frustum;
      frustum.header.frame_id = world_frame_;
      frustum.header.stamp = stamp;
      frustum.ns = i == 0 ? "best_view" : "views";
      frustum.id = i;
      frustum.type = visualization_msgs::Marker::LINE_LIST;
      frustum.action = visualization_msgs::Marker::ADD;
      frustum.pose = ros_bridge::ToRos(view.sensor_pose());
      frustum.scale.x = i == 0 ? 0.006 : 0.002;
      const double share = best > worst ? (view.score() - worst) / (best - worst) : 1.0;
      frustum.color.r = float(share), frustum.color.g = i == 0 ? 1.0f : 0.2f;
      frustum.color.b = float(1 - share), frustum.color.a = 1.0f;
      const double corners[4][2] = {
          {-half_w, -half_h}, {half_w, -half_h}, {half_w, half_h}, {-half_w, half_h}};
      geometry_msgs::Point apex;
      for (int c = 0; c < 4; ++c) {
        geometry_msgs::Point a, b;
        a.x = corners[c][0], a.y = corners[c][1], a.z = depth;
        b.x = corners[(c + 1) % 4][0], b.y = corners[(c + 1) % 4][1], b.z = depth;
        frustum.points.insert(frustum.points.end(), {apex, a, a, b});
      }
      markers.markers.push_back(std::move(frustum));
    }
    view_markers_.publish(markers);
  }

  bool PlanService(vantage_msgs::PlanViews::Request& request,
                   vantage_msgs::PlanViews::Response& response) {
    const CallResult result = Plan(request, &response);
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
      if (!frame.empty() && frame != world_frame_) {
        throw std::runtime_error("poses[" + std::to_string(i) + "] is in '" + frame +
                                 "'; give poses in '" + world_frame_ + "'");
      }
      *request.add_sensor_poses() = FromRos(in.poses[i].pose);
    }
    request.mutable_metric()->set_name(
        in.metric.empty() ? private_.param<std::string>("metric", "fig") : in.metric);
    try {
      AddParams(in.metric_params, "metric_params", request.mutable_metric());
    } catch (const std::invalid_argument& bad) {
      throw std::runtime_error(bad.what());
    }
    v1::EvaluateViewsResponse response;
    const CallResult result = client_->Evaluate(request, &response);
    if (!result.ok) throw std::runtime_error(Explain(result));
    const ros::Time stamp = ros::Time::now();
    for (const v1::ScoredView& view : response.views()) out.views.push_back(ToRos(view, stamp));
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
      none.header.frame_id = world_frame_;
      views_.publish(none);
      visualization_msgs::MarkerArray clear;
      clear.markers.resize(1);
      clear.markers[0].header.frame_id = world_frame_;
      clear.markers[0].action = visualization_msgs::Marker::DELETEALL;
      view_markers_.publish(clear);
      voxel_markers_.publish(clear);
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
  std::unique_ptr<VantageClient> client_;
  std::string world_frame_;
  double tf_timeout_s_ = 0.5;
  bool auto_plan_ = false;
  double marker_period_s_ = 1.0;
  std::vector<std::string> marker_classes_;
  std::mutex session_mutex_;  // one session made at a time (a cloud, a call or a reset)
  mutable std::mutex mutex_;  // guards sensor_ and last_markers_
  v1::SensorConfig sensor_;
  ros::WallTime last_markers_;
  std::atomic<std::uint64_t> dropped_{0};
  ros::Publisher views_, view_markers_, voxel_markers_, stats_;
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
