#include "simulated_camera.h"

#include <cmath>
#include <limits>

#include "reconstruction.h"
#include "robot_setup.h"
#include "vantage/sensor.h"
#include "vantage/sim/coverage.h"
#include "vantage/sim/objects.h"
#include "vantage/sim/range_simulator.h"

namespace vantage::ros_bridge {

struct SimulatedCamera::State {
  CameraOptions options;
  sim_client::SimConfig sim;  // vantage-sim's settings for the same object and camera
  sim::Mesh mesh;
  std::unique_ptr<sim::RangeSimulator> simulator;
  std::unique_ptr<Sensor> sensor;
  std::vector<Vec3> samples;
};

std::unique_ptr<SimulatedCamera> SimulatedCamera::Make(const CameraOptions& options,
                                                       std::string* error) {
  auto state = std::make_unique<State>();
  state->options = options;
  StatusOr<sim::Mesh> mesh = sim::LoadObject(options.object, options.size);
  if (!mesh.ok()) {
    *error = mesh.status().message();
    return nullptr;
  }
  state->mesh = std::move(*mesh);
  if (Status turned = sim_client::TurnUpright(options.up, &state->mesh); !turned.ok()) {
    *error = turned.message();
    return nullptr;
  }
  const SensorConfig sensor{
      options.width,     options.height,   options.horizontal_fov_deg, options.vertical_fov_deg,
      options.min_depth, options.max_depth};
  if (Status valid = ValidateSensorConfig(sensor); !valid.ok()) {
    *error = valid.message();
    return nullptr;
  }
  state->sensor = std::make_unique<Sensor>(sensor);
  state->simulator = std::make_unique<sim::RangeSimulator>(state->mesh);
  state->samples = sim::SampleSurface(state->mesh, options.samples, options.seed);
  sim_client::SimConfig& sim = state->sim;
  sim.object = options.object;
  sim.size = options.size;
  sim.resolution = options.resolution;
  sim.width = options.width;
  sim.height = options.height;
  sim.horizontal_fov_deg = options.horizontal_fov_deg;
  sim.vertical_fov_deg = options.vertical_fov_deg;
  sim.min_depth = options.min_depth;
  sim.max_depth = options.max_depth;
  return std::unique_ptr<SimulatedCamera>(new SimulatedCamera(std::move(state)));
}

SimulatedCamera::SimulatedCamera(std::unique_ptr<State> state) : state_(std::move(state)) {}
SimulatedCamera::~SimulatedCamera() = default;

// vantage-sim's own session and first view, so the loop over ROS starts where it does.
void SimulatedCamera::Workspace(Eigen::Vector3d* min, Eigen::Vector3d* max) const {
  const Box workspace = sim_client::MakeSessionConfig(state_->sim, state_->mesh).model.workspace;
  *min = workspace.min;
  *max = workspace.max;
}

Eigen::Isometry3d SimulatedCamera::InitialPose(double radius) const {
  sim_client::SimConfig sim = state_->sim;
  sim.view_radius = radius;
  const SessionConfig session = sim_client::MakeSessionConfig(sim, state_->mesh);
  // A free flyer reaches its first view exactly.
  return sim_client::InitialView(sim, session, FreeFlyer(session.robot)).value().sensor_pose;
}

std::vector<float> SimulatedCamera::Scan(const Eigen::Isometry3d& sensor_pose) const {
  const std::vector<Vec3>& rays = state_->sensor->rays();
  std::vector<float> cloud(rays.size() * 3, std::numeric_limits<float>::quiet_NaN());
  const SensorConfig& config = state_->sensor->config();
  const Vec3 origin = sensor_pose.translation();
  // As RangeSimulator::Scan, ray by ray, so each pixel keeps its place.
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const double range = state_->simulator->CastRay(origin, sensor_pose.linear() * rays[i]);
    if (range < config.min_depth || range > config.max_depth) continue;
    const Vec3 point = range * rays[i];
    cloud[3 * i] = float(point.x());
    cloud[3 * i + 1] = float(point.y());
    cloud[3 * i + 2] = float(point.z());
  }
  return cloud;
}

double SimulatedCamera::Coverage(const std::vector<Eigen::Vector3d>& occupied) const {
  return sim::Coverage(state_->samples, occupied, state_->options.resolution);
}

}  // namespace vantage::ros_bridge
