#include "reconstruction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "flight.h"
#include "vantage/registry.h"
#include "vantage/sim/coverage.h"
#include "vantage/sim/range_simulator.h"
#include "visible_surface.h"

namespace vantage::sim_client {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

PlanRequest MakeRequest(const SimConfig& config, int view) {
  PlanRequest query;
  query.engine = config.engine;
  query.ray_stride = config.ray_stride;
  query.coarse_stride = config.coarse_stride;
  query.shortlist = config.shortlist;
  query.top_k = 1;
  const std::string seed = std::to_string((config.seed * 1000 + view) % 2147483647);
  if (config.metric == "random_views" && config.robot.kind != RobotKind::kFreeFlyer &&
      config.robot.kind != RobotKind::kDrone) {
    // The baseline for a robot: one random state of those that look at the object.
    query.synthesis = "state_space";
    query.synthesis_params = config.synthesis_params;
    query.synthesis_params["count"] = "1";
    query.synthesis_params["seed"] = seed;
    query.synthesis_params.erase("sampling");
    query.metric = "fig";
    return query;
  }
  if (config.metric == "random_views") {
    // The baseline: one random view on the sphere, a new draw each time.
    query.synthesis = "random";
    const std::string radius = std::to_string(config.view_radius);
    query.synthesis_params = {
        {"count", "1"}, {"min_radius", radius}, {"max_radius", radius}, {"seed", seed}};
    query.metric = "fig";
    // The one view drawn may be out of the robot's reach: taken all the same, without a path.
    query.include_unreachable = config.fly_paths;
    query.paths = config.fly_paths ? 1 : 0;
    return query;
  }
  query.synthesis = config.synthesis;
  query.synthesis_params = SynthesisParams(config);
  query.metric = config.metric;
  query.metric_params = config.metric_params;
  if (config.views_per_plan > 1) {
    query.top_k = config.views_per_plan;
    query.selection = config.set_selection;
  }
  if (config.fly_paths) query.paths = 1;
  return query;
}

}  // namespace

ParamMap SynthesisParams(const SimConfig& config) {
  ParamMap params = config.synthesis_params;
  if (config.synthesis == "view_sphere" && !params.count("radius") && config.sphere_radius > 0) {
    params["radius"] = std::to_string(config.sphere_radius);
  }
  return params;
}

SessionConfig MakeSessionConfig(const SimConfig& config, const sim::Mesh& mesh) {
  SessionConfig spec;
  spec.model.resolution = config.resolution;
  spec.model.surface_update = config.surface_update;
  // The object's bounds with a margin, so the planner sees the space around the surface.
  const Box bounds = mesh.Bounds();
  const double margin = std::max(3 * config.resolution, 0.1 * bounds.Size().maxCoeff());
  spec.model.workspace =
      Box{bounds.min - Vec3::Constant(margin), bounds.max + Vec3::Constant(margin)};
  if (config.robot.kind != RobotKind::kFreeFlyer) {
    // The object stands on a table: the workspace starts a voxel above its top, as a real
    // setup's would, so the table is not modelled (rays grazing it would flip its voxels).
    spec.model.workspace.min.z() = bounds.min.z() + config.resolution;
  }
  spec.sensor = SensorConfig{
      config.width,     config.height,   config.horizontal_fov_deg, config.vertical_fov_deg,
      config.min_depth, config.max_depth};
  const double reach = 2.5 * config.view_radius;
  FreeFlyerConfig flyer;
  flyer.position_limits = Box{Vec3::Constant(-reach), Vec3::Constant(reach)};
  spec.robot = PlaceRobot(config.robot, bounds, bounds.min.z(), flyer);
  const bool moves = config.robot.kind == RobotKind::kFreeFlyer ||
                     config.robot.kind == RobotKind::kDrone || config.robot.kind == RobotKind::kArm;
  if (moves && (config.fly_paths || config.robot.kind == RobotKind::kDrone)) {
    spec.navigation.enabled = true;
    spec.navigation.resolution = config.navigation_resolution;
    spec.navigation.body_radius = config.body_radius;
    spec.navigation.link_radius = config.link_radius;
    spec.navigation.unknown = config.unknown_space;
    if (config.robot.kind == RobotKind::kArm) {
      // The arm's reach, floored by the table top it stands on: no link goes below it.
      Box box = MovementLimits(spec.robot);
      box.min.z() = std::max(box.min.z(), bounds.min.z());
      spec.navigation.box = box;
      // A joint-space search takes longer than a flight's (typically tens of ms, but the sampling
      // planner's time is wall time): room enough that a busy machine does not lose a path.
      spec.navigation.path_time_limit_s = 5;
    }
  }
  return spec;
}

StatusOr<View> InitialView(const SimConfig& config, const SessionConfig& session,
                           const Robot& robot) {
  const Vec3 centre = session.model.workspace.Center();
  if (config.robot.kind == RobotKind::kTurntable) {
    // Angle and rail height 0 where the limits allow it, else the middle of their range.
    RobotState start;
    for (const StateVariable& variable : robot.StateSpace()) {
      start.push_back(variable.min <= 0 && 0 <= variable.max ? 0.0
                                                             : 0.5 * (variable.min + variable.max));
    }
    if (!robot.IsFeasible(start)) {
      return Status::InvalidArgument("the turntable's first state is outside its limits");
    }
    return View{robot.SensorPose(start), start};
  }
  Vec3 from = Vec3(1, 0, 0.3).normalized();
  if (config.random_start) {
    // Uniform on the sphere: z uniform in [-1, 1], the azimuth uniform.
    std::mt19937_64 engine(config.seed * 0x9E3779B97F4A7C15ull + 1);
    const auto uniform = [&engine] { return double(engine() >> 11) * 0x1.0p-53; };
    const double z = 2 * uniform() - 1, phi = 2 * M_PI * uniform();
    const double ring = std::sqrt(std::max(0.0, 1 - z * z));
    from = Vec3(ring * std::cos(phi), ring * std::sin(phi), z);
  }
  Pose first = LookAt(centre + config.view_radius * from, centre);
  if (config.robot.kind == RobotKind::kArm) {
    Vec3 toward = session.robot.arm.base_pose.translation() - centre;
    toward.z() = 0;
    if (toward.norm() < 1e-6) toward = Vec3::UnitX();
    const Vec3 eye = centre + 0.45 * (toward.normalized() + Vec3(0, 0, 0.8)).normalized();
    first = LookAt(eye, centre);
  }
  std::optional<RobotState> state = robot.StateForSensorPose(first);
  if (!state) {
    return Status::InvalidArgument(
        "the first view (looking at the object from its robot's side) is out of the robot's "
        "reach; move the robot closer");
  }
  return View{robot.ReachedSensorPose(*state, first), *state};
}

std::string ProgressLine(const StepRecord& step, const SimConfig& config) {
  char line[256];
  const Vec3 p = step.sensor_pose.translation();
  std::snprintf(line, sizeof(line),
                "view %2d/%d  at (%6.3f, %6.3f, %6.3f)  score %10.2f  coverage %5.1f %%  "
                "points %6zu  plan %7.1f ms",
                step.view, config.max_views, p.x(), p.y(), p.z(), step.score, 100.0 * step.coverage,
                step.points, step.plan_ms);
  std::string text = line;
  if (config.fly_paths && step.view > 1) {
    std::snprintf(line, sizeof(line), "  flew %5.2f m (straight %5.2f)%s", step.travelled_m,
                  step.straight_m, step.flew_path ? "" : " without a path");
    text += line;
  }
  for (const std::string& warning : step.warnings) text += "\n  warning: " + warning;
  return text;
}

StatusOr<SimResult> RunReconstruction(const SimConfig& config, const sim::Mesh& mesh,
                                      Backend& backend, const ProgressFn& progress) {
  if (config.max_views < 1) return Status::InvalidArgument("max-views must be >= 1");
  const Clock::time_point start = Clock::now();
  const SessionConfig session = MakeSessionConfig(config, mesh);
  if (!config.resume_session.empty()) {
    VANTAGE_RETURN_IF_ERROR(backend.AttachSession(config.resume_session));
  } else if (!config.prior_file.empty()) {
    std::ifstream file(config.prior_file, std::ios::binary);
    if (!file) return Status::InvalidArgument("cannot read the prior " + config.prior_file);
    std::ostringstream data;
    data << file.rdbuf();
    const bool full = config.prior_file.size() > 3 &&
                      config.prior_file.compare(config.prior_file.size() - 3, 3, ".ot") == 0;
    VANTAGE_RETURN_IF_ERROR(backend.ImportSession(
        session, data.str(), full ? ModelFormat::kFull : ModelFormat::kBinary));
  } else {
    VANTAGE_RETURN_IF_ERROR(backend.CreateSession(session));
  }
  const Sensor sensor(session.sensor);
  StatusOr<std::shared_ptr<const Robot>> robot = MakeRobot(session.robot);
  if (!robot.ok()) return robot.status();
  const SimScene scene = MakeScene(mesh, config.robot, config.obstacles);
  const sim::RangeSimulator simulator(scene.mesh);
  const double tolerance = CoverageTolerance(config);
  SimResult result;
  const std::vector<Vec3> samples = CoverageSamples(config, mesh, scene, &result.samples_on_table);
  std::vector<Vec3> visible_samples;
  if (config.oracle_voxels) {
    visible_samples = sim::SamplesNear(samples, *config.oracle_voxels, tolerance);
    result.visible_share = samples.empty() ? 0.0 : double(visible_samples.size()) / samples.size();
  }
  const sim::NoiseConfig noise{config.noise_stddev, config.seed};
  StatusOr<View> initial = InitialView(config, session, **robot);
  if (!initial.ok()) return initial.status();

  // Sensing: the simulated camera at the view. Rays without a return go as misses, which clear
  // free space out to the sensor's max depth (the session updates only the workspace).
  int sensed = 0;  // views sensed so far: the seed of each view's noise
  const Reconstructor::SenseFn sense = [&](const View& view) -> StatusOr<Scan> {
    sim::SimulatedScan simulated =
        simulator.Scan(sensor, view.sensor_pose, noise, std::uint64_t(++sensed));
    Scan scan;
    scan.sensor_pose = view.sensor_pose;
    scan.points = std::move(simulated.points);
    scan.region = config.region;
    if (!config.clear_misses) return scan;
    if (!config.misses_as_points) {
      scan.misses = std::move(simulated.no_returns);
      return scan;
    }
    for (const Vec3& direction : simulated.no_returns) {
      scan.points.push_back(2 * config.max_depth * direction);
    }
    // Nothing beyond the workspace's farthest corner matters to the planner.
    const Box& box = session.model.workspace;
    double max_range = 0;
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 c((corner & 1) ? box.max.x() : box.min.x(),
                   (corner & 2) ? box.max.y() : box.min.y(),
                   (corner & 4) ? box.max.z() : box.min.z());
      max_range = std::max(max_range, (c - view.sensor_pose.translation()).norm());
    }
    scan.max_range = std::min(max_range, config.max_depth);
    return scan;
  };

  // The simulated robot is wherever it is asked to be, along the path when there is one: each
  // path is checked against the true scene, with the body's (or the links') radius.
  FlightFigures& flight = result.flight;
  const bool arm = config.robot.kind == RobotKind::kArm;
  FlightCheck check(simulator, **robot, *initial, config.fly_paths,
                    arm ? config.link_radius : config.body_radius, &flight);
  const auto move = [&check](const View& view, const Path* path) -> Status {
    check.Move(view, path);
    return Status::Ok();
  };

  // After each view: the coverage of the model so far, and the progress line.
  const Reconstructor::StepFn record_step = [&](const ReconstructionStep& step) -> Status {
    StatusOr<std::vector<Vec3>> occupied = backend.OccupiedCentres();
    if (!occupied.ok()) return occupied.status();
    StepRecord record;
    record.view = int(step.iteration) + 1;
    record.sensor_pose = step.view.sensor_pose;
    record.score = step.expected_score;
    record.coverage = sim::Coverage(samples, *occupied, tolerance);
    if (config.oracle_voxels) {
      record.visible_coverage = sim::Coverage(visible_samples, *occupied, tolerance);
    }
    record.points = step.points;
    record.scan_ms = step.sense_ms;
    record.integrate_ms = step.integrate_ms;
    record.plan_ms = step.plan_ms;
    record.plan_wall_ms = step.plan_wall_ms;
    // The camera's way (an arm's path length is its joint-space cost, not metres).
    record.travelled_m = step.iteration == 0 ? 0 : check.last_travelled_m();
    record.flew_path = step.flew_path;
    record.straight_m = step.iteration == 0 ? 0 : check.last_straight_m();
    record.true_clearance = check.last_clearance();
    for (const ScanWarning& warning : step.integration.warnings) {
      record.warnings.push_back(warning.message);
    }
    if (step.iteration > 0) {
      flight.travelled_m += record.travelled_m;
      flight.straight_m += record.straight_m;
      flight.paths += step.flew_path;
      flight.straight_moves += !step.flew_path;
    }
    if (record.coverage >= 0.90 && flight.to_90_m < 0) flight.to_90_m = flight.travelled_m;
    if (record.coverage >= 0.95 && flight.to_95_m < 0) flight.to_95_m = flight.travelled_m;
    if (progress) progress(record, config);
    result.steps.push_back(record);
    return Status::Ok();
  };

  StopCriteria criteria;
  criteria.max_scans = std::uint64_t(config.max_views);
  criteria.min_relative_information = config.min_relative_information;
  // The simulated robot is wherever it is asked to be.
  Reconstructor reconstructor(backend, move, sense);
  reconstructor.set_views_per_plan(config.views_per_plan);
  StatusOr<ReconstructionResult> run = reconstructor.Run(
      *initial, [&](std::uint32_t iteration) { return MakeRequest(config, int(iteration) + 1); },
      criteria, record_step);
  if (!run.ok()) return run.status();
  result.stop_reason =
      run->stop.reason == StopReason::kMaxScans ? "max_views" : StopReasonName(run->stop.reason);
  result.total_s = MillisecondsSince(start) / 1000.0;
  return result;
}

Status WriteReports(const std::string& dir, const SimConfig& config, const SimResult& result) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) return Status::InvalidArgument("cannot create " + dir + ": " + error.message());
  nlohmann::json summary;
  summary["final_coverage"] = result.steps.empty() ? 0.0 : result.steps.back().coverage;
  summary["stop_reason"] = result.stop_reason;
  summary["robot"] = RobotKindName(config.robot.kind);
  summary["samples_on_table"] = result.samples_on_table;
  nlohmann::json coverage = nlohmann::json::array(), views = nlohmann::json::array();
  nlohmann::json plan_ms = nlohmann::json::array(), scan_ms = nlohmann::json::array(),
                 integrate_ms = nlohmann::json::array();
  for (const StepRecord& step : result.steps) {
    coverage.push_back(step.coverage);
    const Vec3 p = step.sensor_pose.translation();
    Eigen::Quaterniond q(step.sensor_pose.linear());
    views.push_back({{"view", step.view},
                     {"position", {p.x(), p.y(), p.z()}},
                     {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                     {"score", step.score},
                     {"points", step.points}});
    plan_ms.push_back(step.plan_ms);
    scan_ms.push_back(step.scan_ms);
    integrate_ms.push_back(step.integrate_ms);
  }
  summary["coverage"] = coverage;
  if (result.visible_share >= 0) {
    // Against what the oracle's views see at all.
    nlohmann::json visible = nlohmann::json::array();
    for (const StepRecord& step : result.steps) visible.push_back(step.visible_coverage);
    summary["visible_share"] = result.visible_share;
    summary["visible_coverage"] = visible;
  }
  summary["views"] = views;
  summary["timings"] = {{"plan_ms", plan_ms},
                        {"scan_ms", scan_ms},
                        {"integrate_ms", integrate_ms},
                        {"total_s", result.total_s}};
  if (config.fly_paths) {
    const FlightFigures& flight = result.flight;
    summary["flight"] = {{"travelled_m", flight.travelled_m},
                         {"straight_m", flight.straight_m},
                         {"travelled_to_90_m", flight.to_90_m},
                         {"travelled_to_95_m", flight.to_95_m},
                         {"paths", flight.paths},
                         {"straight_moves", flight.straight_moves},
                         {"collisions", flight.collisions},
                         {"least_true_clearance_m", flight.least_clearance},
                         {"straight_lines_nearer_than_the_body", flight.straight_collisions},
                         {"straight_least_true_clearance_m", flight.straight_least_clearance},
                         {"unknown_voxels_crossed", flight.unknown_voxels},
                         {"body_radius", config.body_radius},
                         {"navigation_resolution", config.navigation_resolution},
                         {"unknown_space", UnknownSpaceName(config.unknown_space)}};
  }
  summary["configuration"] = {
      {"object", config.object},
      {"size", config.size},
      {"synthesis", config.synthesis},
      {"synthesis_params", config.synthesis_params},
      {"metric", config.metric},
      {"metric_params", config.metric_params},
      {"max_views", config.max_views},
      {"seed", config.seed},
      {"resolution", config.resolution},
      {"sensor", {config.width, config.height}},
      {"fov_deg", {config.horizontal_fov_deg, config.vertical_fov_deg}},
      {"depth", {config.min_depth, config.max_depth}},
      {"view_radius", config.view_radius},
      {"sphere_radius", config.sphere_radius},
      {"noise_stddev", config.noise_stddev},
      {"clear_misses", config.clear_misses},
      {"misses_as_points", config.misses_as_points},
      {"integration_region",
       config.region == IntegrationRegion::kWorkspace ? "workspace" : "everywhere"},
      {"surface_update", SurfaceUpdateName(config.surface_update)},
      {"engine", EngineKindName(config.engine)},
      {"ray_stride", config.ray_stride},
      {"coarse_stride", config.coarse_stride},
      {"shortlist", config.shortlist},
      {"coverage_samples", config.coverage_samples},
      {"coverage_tolerance",
       config.coverage_tolerance > 0 ? config.coverage_tolerance : config.resolution}};
  std::ofstream(dir + "/summary.json") << summary.dump(2) << "\n";

  std::ofstream csv(dir + "/coverage.csv");
  csv << "view,coverage,score,points,plan_ms\n";
  for (const StepRecord& step : result.steps) {
    csv << step.view << "," << step.coverage << "," << step.score << "," << step.points << ","
        << step.plan_ms << "\n";
  }
  std::vector<double> curve;
  for (const StepRecord& step : result.steps) curve.push_back(step.coverage);
  std::ofstream(dir + "/coverage.svg")
      << CoverageSvg(config.object + ": " + config.synthesis + " + " + config.metric,
                     {{config.metric, curve}}, config.max_views);
  if (!csv) return Status::InvalidArgument("cannot write into " + dir);
  return Status::Ok();
}

std::string CoverageSvg(const std::string& title,
                        const std::vector<std::pair<std::string, std::vector<double>>>& series,
                        int max_views) {
  const int width = 720, height = 440, left = 60, right = 190, top = 40, bottom = 50;
  const double plot_w = width - left - right, plot_h = height - top - bottom;
  const auto x_of = [&](double view) {
    return left + plot_w * (view - 1) / std::max(1, max_views - 1);
  };
  const auto y_of = [&](double coverage) { return top + plot_h * (1.0 - coverage); };
  static const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height
      << "' font-family='sans-serif' font-size='12'>\n"
      << "<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='" << left << "' y='24' font-size='15'>" << title << "</text>\n";
  for (int percent = 0; percent <= 100; percent += 20) {
    const double y = y_of(percent / 100.0);
    svg << "<line x1='" << left << "' y1='" << y << "' x2='" << left + plot_w << "' y2='" << y
        << "' stroke='#ddd'/>\n<text x='" << left - 8 << "' y='" << y + 4 << "' text-anchor='end'>"
        << percent << "%</text>\n";
  }
  for (int view = 1; view <= max_views; ++view) {
    svg << "<text x='" << x_of(view) << "' y='" << top + plot_h + 18 << "' text-anchor='middle'>"
        << view << "</text>\n";
  }
  svg << "<text x='" << left + plot_w / 2 << "' y='" << height - 10
      << "' text-anchor='middle'>views</text>\n"
      << "<rect x='" << left << "' y='" << top << "' width='" << plot_w << "' height='" << plot_h
      << "' fill='none' stroke='black'/>\n";
  for (std::size_t s = 0; s < series.size(); ++s) {
    const char* colour = kColours[s % 10];
    svg << "<polyline fill='none' stroke='" << colour << "' stroke-width='2' points='";
    for (std::size_t i = 0; i < series[s].second.size(); ++i) {
      svg << x_of(double(i + 1)) << "," << y_of(series[s].second[i]) << " ";
    }
    svg << "'/>\n<text x='" << left + plot_w + 10 << "' y='" << top + 16 * (s + 1) << "' fill='"
        << colour << "'>" << series[s].first << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

namespace {

bool Declares(const std::vector<ParamSpec>& specs, const std::string& key) {
  for (const ParamSpec& spec : specs) {
    if (spec.name == key) return true;
  }
  return false;
}

// The parameters a strategy declares (none for an unknown name: the planner reports it).
template <typename Info>
std::vector<ParamSpec> SpecsOf(const std::vector<Info>& infos, const std::string& name) {
  for (const Info& info : infos) {
    if (info.name == name) return info.params;
  }
  return {};
}

}  // namespace

Status RouteParams(const std::string& text, SimConfig* config, bool skip_undeclared) {
  const std::vector<ParamSpec> synthesis = SpecsOf(RegisteredSynthesisMethods(), config->synthesis);
  const std::vector<ParamSpec> metric = SpecsOf(RegisteredMetrics(), config->metric);
  std::stringstream stream(text);
  for (std::string pair; std::getline(stream, pair, ',');) {
    if (pair.empty()) continue;
    const auto equals = pair.find('=');
    if (equals == std::string::npos) {
      return Status::InvalidArgument("--params: '" + pair + "' is not key=value");
    }
    std::string key = pair.substr(0, equals);
    const std::string value = pair.substr(equals + 1);
    if (key.rfind("synthesis.", 0) == 0) {
      if (skip_undeclared && !Declares(synthesis, key.substr(10))) continue;
      config->synthesis_params[key.substr(10)] = value;
    } else if (key.rfind("metric.", 0) == 0) {
      if (skip_undeclared && !Declares(metric, key.substr(7))) continue;
      config->metric_params[key.substr(7)] = value;
    } else if (skip_undeclared && !Declares(synthesis, key) && !Declares(metric, key)) {
      continue;
    } else if (Declares(synthesis, key)) {
      config->synthesis_params[key] = value;
    } else if (Declares(metric, key)) {
      config->metric_params[key] = value;
    } else {
      return Status::InvalidArgument("--params: neither synthesis '" + config->synthesis +
                                     "' nor metric '" + config->metric + "' takes '" + key + "'");
    }
  }
  return Status::Ok();
}

}  // namespace vantage::sim_client
