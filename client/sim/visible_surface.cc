#include "visible_surface.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "vantage/registry.h"
#include "vantage/sim/coverage.h"
#include "vantage/sim/range_simulator.h"

namespace vantage::sim_client {

std::vector<Vec3> HitVoxelCentres(const sim::RangeSimulator& simulator, const Sensor& sensor,
                                  const std::vector<Pose>& views, double resolution) {
  std::set<std::array<std::int64_t, 3>> voxels;
  for (const Pose& view : views) {
    for (const Vec3& point : simulator.Scan(sensor, view).points) {
      const Vec3 world = view * point;
      voxels.insert({std::int64_t(std::floor(world.x() / resolution)),
                     std::int64_t(std::floor(world.y() / resolution)),
                     std::int64_t(std::floor(world.z() / resolution))});
    }
  }
  std::vector<Vec3> centres;
  centres.reserve(voxels.size());
  for (const auto& key : voxels) {
    const Vec3 corner(static_cast<double>(key[0]), static_cast<double>(key[1]),
                      static_cast<double>(key[2]));
    centres.push_back((corner + Vec3::Constant(0.5)) * resolution);
  }
  return centres;
}

std::vector<Vec3> CoverageSamples(const SimConfig& config, const sim::Mesh& mesh,
                                  const SimScene& scene, std::size_t* dropped) {
  std::vector<Vec3> samples = sim::SampleSurface(mesh, config.coverage_samples, config.seed);
  const double lowest = scene.table_top + config.resolution;
  const std::size_t all = samples.size();
  samples.erase(std::remove_if(samples.begin(), samples.end(),
                               [&](const Vec3& sample) { return sample.z() < lowest; }),
                samples.end());
  if (dropped != nullptr) *dropped = all - samples.size();
  return samples;
}

double CoverageTolerance(const SimConfig& config) {
  return config.coverage_tolerance > 0 ? config.coverage_tolerance : config.resolution;
}

StatusOr<ReachableFigures> ReachableCoverage(const SimConfig& config, const sim::Mesh& mesh,
                                             std::size_t views) {
  const SessionConfig session = MakeSessionConfig(config, mesh);
  StatusOr<std::shared_ptr<const Robot>> robot = MakeRobot(session.robot);
  if (!robot.ok()) return robot.status();
  StatusOr<PartialModel> model = PartialModel::Create(session.model);
  if (!model.ok()) return model.status();
  const Sensor sensor(session.sensor);
  const SimScene scene = MakeScene(mesh, config.robot, config.obstacles);
  const std::vector<Vec3> samples = CoverageSamples(config, mesh, scene, nullptr);

  ParamMap params = {{"count", std::to_string(views)}};
  std::string synthesis = "view_sphere";
  if (config.robot.kind == RobotKind::kFreeFlyer || config.robot.kind == RobotKind::kDrone) {
    params["radius"] = std::to_string(config.view_radius);
  } else {
    synthesis = "state_space";
    for (const auto& [key, value] : config.synthesis_params) params.emplace(key, value);
    params["count"] = std::to_string(views);
    params["seed"] = std::to_string(config.seed);
  }
  StatusOr<std::unique_ptr<SynthesisMethod>> method = MakeSynthesisMethod(synthesis, params);
  if (!method.ok()) return method.status();
  const WorkspaceGrid grid(*model);
  const SynthesisContext context{*model, grid, sensor, **robot, session.model.workspace.Center()};
  StatusOr<std::vector<View>> candidates = (*method)->GenerateViews(context, {});
  if (!candidates.ok()) return candidates.status();
  std::vector<Pose> reachable;
  for (const View& view : *candidates) {
    if (view.state.empty() && !(*robot)->StateForSensorPose(view.sensor_pose)) continue;
    if (!view.state.empty() && !(*robot)->IsFeasible(view.state)) continue;
    reachable.push_back(view.sensor_pose);
  }
  const sim::RangeSimulator simulator(scene.mesh);
  const std::vector<Vec3> centres =
      HitVoxelCentres(simulator, sensor, reachable, config.resolution);
  return ReachableFigures{sim::Coverage(samples, centres, CoverageTolerance(config)),
                          reachable.size()};
}

StatusOr<std::vector<Vec3>> OracleVisibleVoxels(const SimConfig& config, const sim::Mesh& mesh,
                                                const OracleConfig& oracle) {
  if (config.robot.kind != RobotKind::kFreeFlyer) {
    return Status::InvalidArgument(
        "the oracle-visible surface is the free flyer's (views on spheres about the object); for "
        "a robot, --reachable measures what its reachable views see");
  }
  if (oracle.radii.empty() || oracle.views_per_radius == 0) {
    return Status::InvalidArgument("the oracle needs at least one radius and one view");
  }
  const SessionConfig session = MakeSessionConfig(config, mesh);
  const Sensor sensor(session.sensor);
  const Vec3 centre = session.model.workspace.Center();
  std::vector<Pose> views;
  for (const double radius : oracle.radii) {
    if (!(radius > 0)) return Status::InvalidArgument("an oracle radius must be positive");
    for (const Vec3& direction : FibonacciDirections(std::int64_t(oracle.views_per_radius))) {
      views.push_back(LookAt(centre + radius * direction, centre));
    }
  }
  const SimScene scene = MakeScene(mesh, config.robot, config.obstacles);
  const sim::RangeSimulator simulator(scene.mesh);
  return HitVoxelCentres(simulator, sensor, views, config.resolution);
}

}  // namespace vantage::sim_client
