// The bridge's conversions without a ROS master: a PointCloud2's layout checked and its points
// and NaN pixels read into a scan request, voxel centres decoded, poses, views and paths
// converted, markers built. C++17, like the bridge (Debian's ROS headers do not compile as C++20).
#include "cloud_conversion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "markers.h"
#include "ros_conversions.h"

namespace vantage::ros_bridge {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A little-endian float32 xyz cloud of width x height points; point_step and row_step may pad.
sensor_msgs::PointCloud2 MakeCloud(std::uint32_t width, std::uint32_t height,
                                   const std::vector<float>& xyz, std::uint32_t point_step = 12,
                                   std::uint32_t row_pad = 0) {
  sensor_msgs::PointCloud2 cloud;
  cloud.width = width;
  cloud.height = height;
  cloud.point_step = point_step;
  cloud.row_step = width * point_step + row_pad;
  const char* names[3] = {"x", "y", "z"};
  for (std::uint32_t i = 0; i < 3; ++i) {
    sensor_msgs::PointField field;
    field.name = names[i];
    field.offset = 4 * i;
    field.datatype = sensor_msgs::PointField::FLOAT32;
    field.count = 1;
    cloud.fields.push_back(field);
  }
  cloud.data.assign(std::size_t(cloud.row_step) * height, 0xAB);
  for (std::uint32_t v = 0; v < height; ++v) {
    for (std::uint32_t u = 0; u < width; ++u) {
      const float* point = xyz.data() + 3 * (v * width + u);
      std::memcpy(cloud.data.data() + v * cloud.row_step + u * point_step, point, 12);
    }
  }
  return cloud;
}

std::vector<float> Floats(const std::string& bytes) {
  std::vector<float> out(bytes.size() / 4);
  std::memcpy(out.data(), bytes.data(), out.size() * 4);
  return out;
}

v1::SensorConfig SmallSensor() {
  v1::SensorConfig sensor;
  sensor.set_width(4);
  sensor.set_height(3);
  sensor.set_horizontal_fov_deg(58);
  sensor.set_vertical_fov_deg(45);
  sensor.set_min_depth(0.1);
  sensor.set_max_depth(3.0);
  return sensor;
}

// Pixel (u, v)'s unit ray through a pinhole camera of SmallSensor's size and angles.
std::vector<double> PixelRay(int u, int v) {
  const double fx = 0.5 * 4 / std::tan(0.5 * 58 * M_PI / 180);
  const double fy = 0.5 * 3 / std::tan(0.5 * 45 * M_PI / 180);
  const double x = (u + 0.5 - 2.0) / fx, y = (v + 0.5 - 1.5) / fy;
  const double norm = std::sqrt(x * x + y * y + 1);
  return {x / norm, y / norm, 1 / norm};
}

TEST(CloudConversion, AWellFormedCloudPassesItsCheck) {
  sensor_msgs::PointCloud2 cloud = MakeCloud(2, 1, {1, 2, 3, 4, 5, 6}, 16, 8);
  std::swap(cloud.fields[0], cloud.fields[2]);  // the order of the fields does not matter
  CloudLayout layout;
  EXPECT_EQ(CheckCloud(CloudBytesOf(cloud), &layout), "");
  EXPECT_EQ(layout.x, 0u);
  EXPECT_EQ(layout.y, 4u);
  EXPECT_EQ(layout.z, 8u);
}

TEST(CloudConversion, ABadLayoutSaysWhatIsWrong) {
  const std::vector<float> xyz = {1, 2, 3, 4, 5, 6};
  CloudLayout layout;
  sensor_msgs::PointCloud2 cloud = MakeCloud(2, 1, xyz);
  cloud.fields.pop_back();
  EXPECT_EQ(CheckCloud(CloudBytesOf(cloud), &layout), "it has no field z");
  cloud = MakeCloud(2, 1, xyz);
  cloud.fields[1].datatype = sensor_msgs::PointField::FLOAT64;
  EXPECT_EQ(CheckCloud(CloudBytesOf(cloud), &layout), "field y is not FLOAT32");
  cloud = MakeCloud(2, 1, xyz);
  cloud.fields[2].offset = 10;
  EXPECT_EQ(CheckCloud(CloudBytesOf(cloud), &layout), "field z lies beyond point_step");
  cloud = MakeCloud(2, 1, xyz);
  cloud.is_bigendian = true;
  EXPECT_EQ(CheckCloud(CloudBytesOf(cloud), &layout), "it is big-endian");
  cloud = MakeCloud(2, 1, xyz);
  cloud.row_step = 20;
  EXPECT_EQ(CheckCloud(CloudBytesOf(cloud), &layout), "row_step is below width * point_step");
  cloud = MakeCloud(2, 1, xyz);
  cloud.data.pop_back();
  EXPECT_EQ(CheckCloud(CloudBytesOf(cloud), &layout), "data is shorter than row_step * height");
}

TEST(CloudConversion, FinitePointsAreHitsAndNaNPixelsTheSensorsRaysInItsOrder) {
  // 4 x 3, padded points and rows; pixels (1, 0) and (3, 2) have no return.
  std::vector<float> xyz;
  for (int i = 0; i < 12; ++i) {
    const bool miss = i == 1 || i == 11;
    xyz.insert(xyz.end(), {miss ? kNaN : float(i), miss ? kNaN : 0.5f * i, miss ? kNaN : 2.0f});
  }
  const sensor_msgs::PointCloud2 cloud = MakeCloud(4, 3, xyz, 20, 4);
  const CloudBytes bytes = CloudBytesOf(cloud);
  CloudLayout layout;
  ASSERT_EQ(CheckCloud(bytes, &layout), "");
  v1::IntegrateScanRequest request;
  std::uint64_t ignored = 0;
  ConvertCloud(bytes, layout, SmallSensor(), &request, &ignored);
  EXPECT_EQ(ignored, 0u);
  const std::vector<float> points = Floats(request.points());
  ASSERT_EQ(points.size(), 3u * 10);
  std::size_t k = 0;
  for (int i = 0; i < 12; ++i) {
    if (i == 1 || i == 11) continue;
    EXPECT_EQ(points[3 * k], float(i));
    EXPECT_EQ(points[3 * k + 1], 0.5f * i);
    EXPECT_EQ(points[3 * k + 2], 2.0f);
    ++k;
  }
  const std::vector<float> misses = Floats(request.miss_directions());
  ASSERT_EQ(misses.size(), 6u);
  const std::vector<double> first = PixelRay(1, 0), second = PixelRay(3, 2);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(misses[c], first[c], 1e-6);
    EXPECT_NEAR(misses[3 + c], second[c], 1e-6);
  }
}

TEST(CloudConversion, NaNPointsOfACloudOfAnotherSizeAreIgnored) {
  // Unorganized (height 1), and organized but not the sensor's size: no rays to give.
  const std::vector<float> xyz = {1, 1, 1, kNaN, kNaN, kNaN, 2, 2, 2, kNaN, 0, 0};
  for (const auto& [width, height] : {std::pair<int, int>{4, 1}, {2, 2}}) {
    const sensor_msgs::PointCloud2 cloud = MakeCloud(width, height, xyz);
    const CloudBytes bytes = CloudBytesOf(cloud);  // borrows the cloud's data
    CloudLayout layout;
    ASSERT_EQ(CheckCloud(bytes, &layout), "");
    v1::IntegrateScanRequest request;
    std::uint64_t ignored = 0;
    ConvertCloud(bytes, layout, SmallSensor(), &request, &ignored);
    EXPECT_EQ(ignored, 2u);
    EXPECT_EQ(Floats(request.points()), (std::vector<float>{1, 1, 1, 2, 2, 2}));
    EXPECT_TRUE(request.miss_directions().empty());
  }
}

TEST(CloudConversion, VoxelCentresAreDecodedAndABrokenLengthIsAnError) {
  const float centers[6] = {0.5f, -1.25f, 2, 3, 4, 5};
  std::string error;
  const std::vector<Point3> points =
      PointsFromBytes(std::string(reinterpret_cast<const char*>(centers), 24), &error);
  EXPECT_EQ(error, "");
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].x, 0.5);
  EXPECT_EQ(points[0].y, -1.25);
  EXPECT_EQ(points[1].z, 5);
  EXPECT_TRUE(PointsFromBytes("", &error).empty());
  EXPECT_EQ(error, "");
  EXPECT_TRUE(PointsFromBytes(std::string(13, '\0'), &error).empty());
  EXPECT_NE(error.find("multiple of 12"), std::string::npos) << error;
}

TEST(RosConversions, PosesAndTransformsGiveTheSamePose) {
  geometry_msgs::Pose pose;
  pose.position.x = 1, pose.position.y = -2, pose.position.z = 3;
  pose.orientation.w = 0.5, pose.orientation.x = 0.5, pose.orientation.y = -0.5;
  pose.orientation.z = 0.5;
  geometry_msgs::Transform transform;
  transform.translation.x = 1, transform.translation.y = -2, transform.translation.z = 3;
  transform.rotation = pose.orientation;
  const v1::Pose from_pose = FromRos(pose), from_transform = FromRos(transform);
  EXPECT_EQ(from_pose.SerializeAsString(), from_transform.SerializeAsString());
  EXPECT_EQ(from_pose.position().y(), -2);
  EXPECT_EQ(from_pose.orientation().y(), -0.5);
  const geometry_msgs::Pose back = ToRos(from_pose);
  EXPECT_EQ(back, pose);
}

TEST(RosConversions, AScoredViewKeepsItsFieldsFrameAndStamp) {
  v1::ScoredView view;
  view.mutable_sensor_pose()->mutable_position()->set_x(0.8);
  view.mutable_sensor_pose()->mutable_orientation()->set_w(1);
  view.set_score(12.5);
  view.set_utility(11);
  view.set_motion_cost(1.5);
  view.set_feasible(true);
  view.add_robot_state(0.8);
  view.mutable_stats()->set_rays(768);
  view.mutable_stats()->set_unknown(40);
  const vantage_msgs::ScoredView out = ToRos(view, "map", ros::Time(7, 9));
  EXPECT_EQ(out.pose.header.frame_id, "map");
  EXPECT_EQ(out.pose.header.stamp, ros::Time(7, 9));
  EXPECT_EQ(out.pose.pose.position.x, 0.8);
  EXPECT_EQ(out.pose.pose.orientation.w, 1);
  EXPECT_EQ(out.score, 12.5);
  EXPECT_EQ(out.utility, 11);
  EXPECT_EQ(out.motion_cost, 1.5);
  EXPECT_TRUE(out.feasible);
  EXPECT_EQ(out.robot_state, std::vector<double>{0.8});
  EXPECT_EQ(out.stats.rays, 768u);
  EXPECT_EQ(out.stats.unknown, 40u);
  // No navigation map: no reachability and no path.
  EXPECT_EQ(out.reachability, vantage_msgs::ScoredView::REACHABILITY_UNSPECIFIED);
  EXPECT_TRUE(out.path.poses.empty());
  EXPECT_EQ(out.path.header.frame_id, "map");
}

TEST(RosConversions, AViewsPathIsOneStampedBodyPosePerWaypoint) {
  v1::ScoredView view;
  view.mutable_robot_pose()->mutable_position()->set_z(0.4);
  view.mutable_robot_pose()->mutable_orientation()->set_z(1);
  view.set_reachability(v1::REACHABILITY_REACHABLE);
  v1::Path* path = view.mutable_path();
  for (double x : {1.0, 0.5, 0.0}) {
    v1::Pose* waypoint = path->add_waypoints();
    waypoint->mutable_position()->set_x(x);
    waypoint->mutable_position()->set_z(0.4);
    waypoint->mutable_orientation()->set_z(1);
  }
  path->set_length(1.0);
  path->set_min_clearance(0.3);
  const vantage_msgs::ScoredView out = ToRos(view, "world", ros::Time(4, 2));
  EXPECT_EQ(out.reachability, vantage_msgs::ScoredView::REACHABILITY_REACHABLE);
  EXPECT_EQ(out.robot_pose.position.z, 0.4);
  EXPECT_EQ(out.robot_pose.orientation.z, 1);
  EXPECT_EQ(out.path.header.frame_id, "world");
  EXPECT_EQ(out.path.header.stamp, ros::Time(4, 2));
  ASSERT_EQ(out.path.poses.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(out.path.poses[i].header, out.path.header);
    EXPECT_EQ(out.path.poses[i].pose.position.x, 1.0 - 0.5 * double(i));
    EXPECT_EQ(out.path.poses[i].pose.orientation.z, 1);
  }
  EXPECT_EQ(out.path.poses.back().pose, out.robot_pose);
  EXPECT_EQ(out.path_length, 1.0);
  EXPECT_EQ(out.path_clearance, 0.3);
  EXPECT_EQ(out.path_error, "");
  view.clear_path();
  view.set_path_error("no path within 0.5 s");
  EXPECT_EQ(ToRos(view, "world", ros::Time()).path_error, "no path within 0.5 s");
}

TEST(Markers, VoxelsAreACubeListInTheirClassColour) {
  v1::VoxelBatch batch;
  batch.set_resolution(0.02);
  const float centers[6] = {0.01f, 0.03f, 0.05f, -0.01f, -0.03f, -0.05f};
  batch.set_centers(std::string(reinterpret_cast<const char*>(centers), 24));
  std::string error;
  const visualization_msgs::Marker marker =
      VoxelMarker("occupied", {batch}, "world", ros::Time(3, 0), &error);
  EXPECT_EQ(error, "");
  EXPECT_EQ(marker.ns, "occupied");
  EXPECT_EQ(marker.type, visualization_msgs::Marker::CUBE_LIST);
  EXPECT_EQ(marker.header.frame_id, "world");
  EXPECT_FLOAT_EQ(marker.scale.x, 0.02);
  ASSERT_EQ(marker.points.size(), 2u);
  EXPECT_FLOAT_EQ(marker.points[1].z, -0.05f);
  EXPECT_GT(marker.color.b, marker.color.r);  // occupied is blue
  // No voxels: an empty list of the default size.
  EXPECT_FLOAT_EQ(VoxelMarker("frontier", {}, "world", ros::Time(), &error).scale.x, 0.01);
}

TEST(Markers, ViewsAreFrustumsAfterADeleteAll) {
  v1::PlanViewsResponse response;
  for (double score : {3.0, 2.0, 1.0}) {
    v1::ScoredView* view = response.add_views();
    view->set_score(score);
    view->mutable_sensor_pose()->mutable_orientation()->set_w(1);
  }
  const visualization_msgs::MarkerArray markers =
      ViewMarkers(response, SmallSensor(), "world", ros::Time(1, 0));
  ASSERT_EQ(markers.markers.size(), 4u);
  EXPECT_EQ(markers.markers[0].action, visualization_msgs::Marker::DELETEALL);
  EXPECT_EQ(markers.markers[1].ns, "best_view");
  EXPECT_EQ(markers.markers[2].ns, "views");
  EXPECT_EQ(markers.markers[1].points.size(), 16u);
  EXPECT_FLOAT_EQ(markers.markers[1].color.r, 1.0f);  // the best red, the worst blue
  EXPECT_FLOAT_EQ(markers.markers[3].color.b, 1.0f);
  EXPECT_GT(markers.markers[1].scale.x, markers.markers[2].scale.x);
}

}  // namespace
}  // namespace vantage::ros_bridge
