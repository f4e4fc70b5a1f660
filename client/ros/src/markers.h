// The bridge's RViz markers: the model's voxels by class (the paper's colours) and the ranked views
// as frustums. C++17: Debian's ROS headers do not compile as C++20.
#pragma once

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <map>
#include <string>
#include <vector>

#include "vantage/v1/planner.pb.h"

namespace vantage::ros_bridge {

namespace v1 = ::vantage::v1;

// The paper's colours: occupied blue, unknown yellow, visible unknown pink, frontier red.
struct ClassStyle {
  v1::VoxelClass voxel_class;
  float r, g, b, a;
};
const std::map<std::string, ClassStyle>& ClassStyles();
std::vector<std::string> ClassNames();

// One class's voxels (the batches of a GetVoxels call) as a CUBE_LIST named after the class; a
// batch whose centres cannot be read leaves *error set and is skipped.
visualization_msgs::Marker VoxelMarker(const std::string& class_name,
                                       const std::vector<v1::VoxelBatch>& batches,
                                       const std::string& frame, const ros::Time& stamp,
                                       std::string* error);

// Each view as a frustum (lines from the sensor to the corners of its image at 0.1 m), coloured
// from red (the best) to blue (the worst), the best drawn thicker; after a DELETEALL.
visualization_msgs::MarkerArray ViewMarkers(const v1::PlanViewsResponse& response,
                                            const v1::SensorConfig& sensor,
                                            const std::string& frame, const ros::Time& stamp);

// One DELETEALL: nothing of an old model stays on a latched topic.
visualization_msgs::MarkerArray ClearMarkers(const std::string& frame);

}  // namespace vantage::ros_bridge
