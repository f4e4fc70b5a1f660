#include "markers.h"

#include <cmath>
#include <utility>

#include "cloud_conversion.h"
#include "ros_conversions.h"

namespace vantage::ros_bridge {

const std::map<std::string, ClassStyle>& ClassStyles() {
  static const std::map<std::string, ClassStyle> styles = {
      {"occupied", {v1::VOXEL_CLASS_OCCUPIED, 0.1f, 0.3f, 0.9f, 1.0f}},
      {"unknown", {v1::VOXEL_CLASS_UNKNOWN, 1.0f, 0.9f, 0.1f, 0.15f}},
      {"visible_unknown", {v1::VOXEL_CLASS_VISIBLE_UNKNOWN, 1.0f, 0.4f, 0.8f, 0.6f}},
      {"frontier", {v1::VOXEL_CLASS_FRONTIER_UNKNOWN, 0.9f, 0.1f, 0.1f, 0.9f}},
  };
  return styles;
}

std::vector<std::string> ClassNames() {
  std::vector<std::string> names;
  for (const auto& [name, style] : ClassStyles()) names.push_back(name);
  return names;
}

visualization_msgs::Marker VoxelMarker(const std::string& class_name,
                                       const std::vector<v1::VoxelBatch>& batches,
                                       const std::string& frame, const ros::Time& stamp,
                                       std::string* error) {
  const ClassStyle& style = ClassStyles().at(class_name);
  visualization_msgs::Marker marker;
  marker.header.frame_id = frame;
  marker.header.stamp = stamp;
  marker.ns = class_name;
  marker.id = 0;
  marker.type = visualization_msgs::Marker::CUBE_LIST;
  marker.action = visualization_msgs::Marker::ADD;
  marker.pose.orientation.w = 1.0;
  marker.color.r = style.r, marker.color.g = style.g, marker.color.b = style.b;
  marker.color.a = style.a;
  for (const v1::VoxelBatch& batch : batches) {
    marker.scale.x = marker.scale.y = marker.scale.z = batch.resolution();
    for (const Point3& center : PointsFromBytes(batch.centers(), error)) {
      geometry_msgs::Point point;
      point.x = center.x, point.y = center.y, point.z = center.z;
      marker.points.push_back(point);
    }
  }
  if (marker.scale.x == 0) marker.scale.x = marker.scale.y = marker.scale.z = 0.01;
  return marker;
}

namespace {

// The frustum's lines in the sensor frame: apex to each corner of the image at `depth`, and
// the image's edges.
std::vector<geometry_msgs::Point> FrustumLines(const v1::SensorConfig& sensor, double depth) {
  const double half_w = depth * std::tan(0.5 * sensor.horizontal_fov_deg() * M_PI / 180);
  const double half_h = depth * std::tan(0.5 * sensor.vertical_fov_deg() * M_PI / 180);
  const double corners[4][2] = {
      {-half_w, -half_h}, {half_w, -half_h}, {half_w, half_h}, {-half_w, half_h}};
  std::vector<geometry_msgs::Point> points;
  geometry_msgs::Point apex;
  for (int c = 0; c < 4; ++c) {
    geometry_msgs::Point a, b;
    a.x = corners[c][0], a.y = corners[c][1], a.z = depth;
    b.x = corners[(c + 1) % 4][0], b.y = corners[(c + 1) % 4][1], b.z = depth;
    points.insert(points.end(), {apex, a, a, b});
  }
  return points;
}

}  // namespace

visualization_msgs::MarkerArray ViewMarkers(const v1::PlanViewsResponse& response,
                                            const v1::SensorConfig& sensor,
                                            const std::string& frame, const ros::Time& stamp) {
  visualization_msgs::MarkerArray markers = ClearMarkers(frame);
  const std::vector<geometry_msgs::Point> lines = FrustumLines(sensor, 0.1);
  const double best = response.views_size() ? response.views(0).score() : 0;
  const double worst =
      response.views_size() ? response.views(response.views_size() - 1).score() : 0;
  for (int i = 0; i < response.views_size(); ++i) {
    const v1::ScoredView& view = response.views(i);
    visualization_msgs::Marker frustum;
    frustum.header.frame_id = frame;
    frustum.header.stamp = stamp;
    frustum.ns = i == 0 ? "best_view" : "views";
    frustum.id = i;
    frustum.type = visualization_msgs::Marker::LINE_LIST;
    frustum.action = visualization_msgs::Marker::ADD;
    frustum.pose = ToRos(view.sensor_pose());
    frustum.scale.x = i == 0 ? 0.006 : 0.002;
    const double share = best > worst ? (view.score() - worst) / (best - worst) : 1.0;
    frustum.color.r = float(share), frustum.color.g = i == 0 ? 1.0f : 0.2f;
    frustum.color.b = float(1 - share), frustum.color.a = 1.0f;
    frustum.points = lines;
    markers.markers.push_back(std::move(frustum));
  }
  return markers;
}

visualization_msgs::MarkerArray ClearMarkers(const std::string& frame) {
  visualization_msgs::MarkerArray clear;
  clear.markers.resize(1);
  clear.markers[0].header.frame_id = frame;
  clear.markers[0].action = visualization_msgs::Marker::DELETEALL;
  return clear;
}

}  // namespace vantage::ros_bridge
