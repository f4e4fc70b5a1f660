// The simulated robot's camera for the ROS loop: vantage::sim's range simulator on a mesh, an
// organized cloud per pose (NaN where a ray has no return), and the coverage of the true surface
// by a model's occupied voxels. C++17 header over the C++20 simulator.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

namespace vantage::ros_bridge {

struct CameraOptions {
  std::string object = "bunny";  // a vantage-sim object name or a mesh file
  double size = 0.4;             // the object's longest side (m)
  std::string up = "z";          // the mesh's up axis
  int width = 160;
  int height = 120;
  double horizontal_fov_deg = 58;
  double vertical_fov_deg = 45;
  double min_depth = 0.1;
  double max_depth = 3.0;
  double resolution = 0.01;  // the model's, for the workspace margin and the coverage tolerance
  std::size_t samples = 20000;
  std::uint64_t seed = 1;
};

class SimulatedCamera {
 public:
  static std::unique_ptr<SimulatedCamera> Make(const CameraOptions& options, std::string* error);
  ~SimulatedCamera();

  // The workspace vantage-sim gives this object: its bounds with a margin.
  void Workspace(Eigen::Vector3d* min, Eigen::Vector3d* max) const;
  // vantage-sim's first view: radius from the centre along (1, 0, 0.3), looking at it.
  Eigen::Isometry3d InitialPose(double radius) const;
  // width x height points (x, y, z in the optical frame, row by row); NaN where nothing is hit
  // within the depth range.
  std::vector<float> Scan(const Eigen::Isometry3d& sensor_pose) const;
  // The share of the surface samples within a voxel of some occupied centre.
  double Coverage(const std::vector<Eigen::Vector3d>& occupied) const;

 private:
  struct State;
  explicit SimulatedCamera(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vantage::ros_bridge
