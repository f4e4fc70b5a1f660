// vantage-sim: a simulated free-flyer sensor reconstructs a mesh through the planner.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "compare.h"
#include "reconstruction.h"
#include "vantage/ray_walk.h"
#include "vantage/registry.h"
#include "vantage/sim/objects.h"
#include "visible_surface.h"

namespace {

using namespace vantage;
using namespace vantage::sim_client;

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, separator)) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

void AddCommonOptions(CLI::App& app, SimConfig& config, std::string& sensor, std::string& engine,
                      std::string& region) {
  app.add_option("--size", config.size, "longest side of the object (m)")->capture_default_str();
  app.add_option("--synthesis", config.synthesis, "synthesis method")->capture_default_str();
  app.add_option("--max-views", config.max_views, "views at most, the first included")
      ->capture_default_str();
  app.add_option("--seed", config.seed, "seed of noise, random views and surface samples")
      ->capture_default_str();
  app.add_option("--resolution", config.resolution, "voxel edge (m)")->capture_default_str();
  app.add_option("--sensor", sensor, "rays, WxH")->capture_default_str();
  app.add_option("--fov", config.horizontal_fov_deg, "horizontal field of view (deg)")
      ->capture_default_str();
  app.add_option("--vfov", config.vertical_fov_deg, "vertical field of view (deg)")
      ->capture_default_str();
  app.add_option("--min-depth", config.min_depth, "sensor min depth (m)")->capture_default_str();
  app.add_option("--max-depth", config.max_depth, "sensor max depth (m)")->capture_default_str();
  app.add_option_function<double>(
         "--radius",
         [&config](double radius) {
           if (!(radius > 0)) throw CLI::ValidationError("--radius must be positive");
           config.view_radius = radius, config.sphere_radius = radius;
         },
         "the first view's distance from the object's centre and the view sphere's radius (m); "
         "without it the first view is 1 m away and the planner fits the view sphere to the "
         "workspace and the camera")
      ->default_str("1.0");
  app.add_option("--noise", config.noise_stddev, "range noise, standard deviation (m)")
      ->capture_default_str();
  app.add_flag("!--keep-misses", config.clear_misses,
               "do not clear free space along rays without a return");
  app.add_flag("--misses-as-points", config.misses_as_points,
               "send misses as points beyond the range (clearing to the workspace's far corner)");
  app.add_option("--region", region,
                 "where scans update the model: workspace (its box and ring) or everywhere")
      ->capture_default_str();
  app.add_option("--views-per-plan", config.views_per_plan,
                 "views taken from each plan: a set of K (--set-selection), visited in its order")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option_function<std::string>(
         "--set-selection",
         [&config](const std::string& name) {
           StatusOr<Selection> selection = SelectionFromName(name);
           if (!selection.ok() || *selection == Selection::kIndependent) {
             throw CLI::ValidationError("--set-selection must be greedy_set or set_cover, got '" +
                                        name + "'");
           }
           config.set_selection = *selection;
         },
         "with --views-per-plan > 1: how the set is chosen, greedy_set or set_cover (fig, vuv)")
      ->default_str("greedy_set");
  app.add_option_function<std::string>(
         "--surface-update",
         [&config](const std::string& name) {
           StatusOr<SurfaceUpdate> update = SurfaceUpdateFromName(name);
           if (!update.ok()) throw CLI::ValidationError(update.status().message());
           config.surface_update = *update;
         },
         "how scans update surface voxels: keep (a seen surface stays) or octomap (OctoMap's "
         "update: misses wear it away)")
      ->default_str("keep");
  app.add_option("--engine", engine, "reference or fast")->capture_default_str();
  app.add_option("--ray-stride", config.ray_stride,
                 "plans trace every n-th pixel of each row and column (0: the planner's choice)")
      ->check(CLI::Range(0, kMaxRayStride))
      ->capture_default_str();
  app.add_option("--coarse-stride", config.coarse_stride,
                 "plans rank every candidate on every n-th of those rays first, then the best "
                 "--shortlist on all of them (0: the planner's choice; 1: one pass)")
      ->check(CLI::Range(0, kMaxRayStride))
      ->capture_default_str();
  app.add_option("--shortlist", config.shortlist,
                 "the candidates a two-pass plan traces with every ray")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--samples", config.coverage_samples, "ground-truth surface samples")
      ->capture_default_str();
  app.add_flag("--fly-paths", config.fly_paths,
               "the free flyer flies the planner's collision-free paths (an arm: its joint paths; "
               "a navigation map in the session), each checked against the true scene");
  app.add_option("--body-radius", config.body_radius, "the flying body's radius (m)")
      ->capture_default_str();
  app.add_option("--link-radius", config.link_radius,
                 "with --fly-paths and an arm: the radius of the capsules that stand for its links "
                 "(m)")
      ->capture_default_str();
  app.add_option("--navigation-resolution", config.navigation_resolution,
                 "voxel edge of the navigation map (m)")
      ->capture_default_str();
  app.add_option_function<std::string>(
      "--obstacles",
      [&config](const std::string& path) {
        StatusOr<std::vector<Box>> boxes = LoadObstacles(path);
        if (!boxes.ok()) throw CLI::ValidationError(boxes.status().message());
        config.obstacles = std::move(*boxes);
      },
      "a YAML file of boxes besides the object (obstacles: [{centre: [x,y,z], size: [sx,sy,sz]}])");
  app.add_flag_callback(
      "--optimistic", [&config] { config.unknown_space = UnknownSpace::kFree; },
      "with --fly-paths: unknown space is flown through (default: it is an obstacle, but for "
      "the clearing radius around the robot)");
}

Status FinishConfig(const std::string& sensor, const std::string& engine, const std::string& region,
                    SimConfig* config) {
  if (region == "workspace") {
    config->region = IntegrationRegion::kWorkspace;
  } else if (region == "everywhere") {
    config->region = IntegrationRegion::kEverywhere;
  } else {
    return Status::InvalidArgument("--region must be workspace or everywhere, got " + region);
  }
  const std::vector<std::string> size = Split(sensor, 'x');
  if (size.size() != 2) return Status::InvalidArgument("--sensor must be WxH, got " + sensor);
  try {
    config->width = std::stoi(size[0]);
    config->height = std::stoi(size[1]);
  } catch (const std::exception&) {
    return Status::InvalidArgument("--sensor must be WxH, got " + sensor);
  }
  StatusOr<EngineKind> kind = EngineKindFromName(engine);
  if (!kind.ok()) return kind.status();
  config->engine = *kind;
  return Status::Ok();
}

int Fail(const Status& status) {
  std::cerr << "vantage-sim: " << status.message() << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vantage-sim: a simulated sensor reconstructs an object through the planner"};
  app.require_subcommand(0, 1);
  SimConfig config;
  std::string server, params, sensor = "160x120", engine = "fast", out = "vantage-sim-out";
  std::string region = "workspace";
  bool in_process = false;
  app.add_option("--server", server, "HOST:PORT of a running vantage-server");
  ClientSecurity security;
  std::string token_file;
  app.add_option("--tls-ca", security.tls.ca,
                 "connect with TLS, trusting the server's certificate from this CA (PEM)");
  app.add_option("--tls-cert", security.tls.cert,
                 "the client certificate (PEM) for a server that requires one (mTLS)");
  app.add_option("--tls-key", security.tls.key, "the private key of --tls-cert (PEM)");
  app.add_option("--token-file", token_file,
                 "a file whose first line is the bearer token (else the VANTAGE_TOKEN variable)");
  app.add_flag("--in-process", in_process, "run the planner in this process instead");
  app.add_option("--object", config.object,
                 "bunny, armadillo, dragon, sphere, box, torus, cup, or a mesh file")
      ->capture_default_str();
  app.add_option("--metric", config.metric, "metric, or random_views")->capture_default_str();
  app.add_option("--params", params, "k=v,... for the synthesis method and the metric");
  app.add_option("--out", out, "folder for summary.json, coverage.csv, coverage.svg, model.bt")
      ->capture_default_str();
  bool keep_session = false;
  app.add_flag("--keep-session", keep_session,
               "leave the session on the server at the end (its id is printed) instead of deleting "
               "it");
  app.add_option("--prior", config.prior_file,
                 "an OctoMap file (.bt or .ot) the model starts as (its resolution is used)");
  app.add_option(
      "--resume", config.resume_session,
      "go on with this session of the server (after a restart, say) instead of a new one");
  app.add_option("--stop-relative", config.min_relative_information,
                 "stop when the NBV's score falls below this share of the first (0: never)")
      ->capture_default_str();
  std::string robot = "free_flyer", robot_config, up = "z";
  app.add_option("--robot", robot,
                 "free_flyer, drone, arm or turntable; an arm or a turntable stands the object on "
                 "a table, a drone on the ground")
      ->capture_default_str();
  app.add_option("--robot-config", robot_config,
                 "the arm's or turntable's RobotConfig, protobuf text or JSON (client/sim/robots/ "
                 "has examples)");
  app.add_option("--up", up, "the mesh's up axis, turned to z (the Stanford meshes are y up)")
      ->capture_default_str();
  std::size_t reachable = 0;
  app.add_option("--reachable", reachable,
                 "first measure the share of the surface N sampled reachable views see at all")
      ->capture_default_str();
  AddCommonOptions(app, config, sensor, engine, region);

  CompareConfig compare;
  std::string objects = "bunny,armadillo,dragon", synthesis = "view_sphere", seeds = "1";
  std::string metrics;
  for (const std::string& metric : compare.metrics)
    metrics += (metrics.empty() ? "" : ",") + metric;
  CLI::App* compare_app = app.add_subcommand(
      "compare", "synthesis methods x metrics x objects x seeds, in this process");
  compare_app->add_option("--objects", objects, "comma-separated")->capture_default_str();
  compare_app->add_option("--synthesis-methods", synthesis, "comma-separated")
      ->capture_default_str();
  compare_app->add_option("--metrics", metrics, "comma-separated (random_views is added)")
      ->capture_default_str();
  compare_app->add_option("--seeds", seeds, "comma-separated")->capture_default_str();
  compare_app->add_option("--out", compare.out_dir, "folder for comparison.md/.csv/.svg")
      ->capture_default_str();
  compare_app->add_option("--params", compare.params,
                          "k=v,... for the strategies: each pair takes the keys its synthesis "
                          "method or metric declares (synthesis.k / metric.k to say which)");
  std::string pairs;
  compare_app->add_option("--pairs", pairs,
                          "comma-separated synthesis:metric pairs, run instead of every "
                          "synthesis method x metric");
  std::size_t oracle_views = 0;
  std::string oracle_radii = "0.6,1.0,1.4";
  compare_app
      ->add_option("--oracle-views", oracle_views,
                   "also measure coverage of what N views on each oracle sphere see at all "
                   "(0: not)")
      ->capture_default_str();
  compare_app
      ->add_option("--oracle-radii", oracle_radii, "the oracle's spheres (m), comma-separated")
      ->capture_default_str();
  compare_app
      ->add_option("--truth-views", compare.truth_views,
                   "with --oracle-views: also plan with the truth (each next view the candidate "
                   "that sees the most of the visible surface not yet seen) for the pairs' "
                   "view_sphere and random candidates, and search every choice of them for the "
                   "fewest views to 95 %, up to N views (0: not)")
      ->capture_default_str();
  compare_app->add_flag("--random-start", compare.base.random_start,
                        "each seed's first view from a random direction on the view sphere");
  AddCommonOptions(*compare_app, compare.base, sensor, engine, region);

  CLI11_PARSE(app, argc, argv);

  if (compare_app->parsed()) {
    if (Status status = FinishConfig(sensor, engine, region, &compare.base); !status.ok()) {
      return Fail(status);
    }
    compare.objects = Split(objects, ',');
    compare.synthesis = Split(synthesis, ',');
    compare.metrics = Split(metrics, ',');
    compare.seeds.clear();
    for (const std::string& seed : Split(seeds, ',')) compare.seeds.push_back(std::stoull(seed));
    for (const std::string& pair : Split(pairs, ',')) {
      const std::size_t colon = pair.find(':');
      if (colon == std::string::npos || colon == 0 || colon + 1 == pair.size()) {
        return Fail(
            Status::InvalidArgument("--pairs takes synthesis:metric pairs, got '" + pair + "'"));
      }
      compare.pairs.emplace_back(pair.substr(0, colon), pair.substr(colon + 1));
    }
    if (oracle_views > 0) {
      OracleConfig oracle;
      oracle.views_per_radius = oracle_views;
      oracle.radii.clear();
      for (const std::string& radius : Split(oracle_radii, ',')) {
        char* end = nullptr;
        const double value = std::strtod(radius.c_str(), &end);
        if (end == radius.c_str() || *end != '\0' || !(value > 0)) {
          return Fail(Status::InvalidArgument(
              "--oracle-radii takes positive radii in metres, got '" + radius + "'"));
        }
        oracle.radii.push_back(value);
      }
      compare.oracle = oracle;
    }
    StatusOr<ComparisonResult> result = RunComparison(compare, std::cout);
    if (!result.ok()) return Fail(result.status());
    std::cout << "\n" << MarkdownTable(result->rows, compare.base.max_views);
    if (compare.oracle) std::cout << "\n" << MethodsTable(result->runs, compare.base.max_views);
    if (!result->truth.empty()) std::cout << "\n" << TruthTable(result->truth, result->runs);
    std::cout << "\nwritten to " << compare.out_dir
              << "/comparison.md, comparison.csv, comparison_curves.csv, comparison_<object>.svg\n";
    return 0;
  }

  if (server.empty() == !in_process)
    return Fail(Status::InvalidArgument("give exactly one of --server HOST:PORT or --in-process"));
  if (Status status = FinishConfig(sensor, engine, region, &config); !status.ok())
    return Fail(status);
  StatusOr<SimRobot> sim_robot = LoadSimRobot(robot, robot_config);
  if (!sim_robot.ok()) return Fail(sim_robot.status());
  config.robot = *sim_robot;
  // A drone flies its paths: its navigation map is part of it.
  if (config.robot.kind == RobotKind::kDrone) config.fly_paths = true;
  if (config.robot.kind != RobotKind::kFreeFlyer && config.robot.kind != RobotKind::kDrone &&
      app.count("--synthesis") == 0) {
    // A robot's views are its states': an arm's drawn at random, a turntable's on a lattice.
    config.synthesis = "state_space";
    if (config.robot.kind == RobotKind::kArm) {
      config.synthesis_params = {{"min_distance", "0.25"}, {"max_distance", "0.8"}};
    } else {
      config.synthesis_params = {{"sampling", "lattice"}};
    }
  }
  if (Status status = RouteParams(params, &config); !status.ok()) return Fail(status);
  StatusOr<sim::Mesh> mesh = sim::LoadObject(config.object, config.size);
  if (!mesh.ok()) return Fail(mesh.status());
  if (Status status = TurnUpright(up, &*mesh); !status.ok()) return Fail(status);
  if (reachable > 0) {
    StatusOr<ReachableFigures> bound = ReachableCoverage(config, *mesh, reachable);
    if (!bound.ok()) return Fail(bound.status());
    std::printf("reachable: %zu sampled views of the %s see %.1f %% of the surface\n", bound->views,
                RobotKindName(config.robot.kind), 100.0 * bound->coverage);
  }
  if (!token_file.empty()) {
    std::ifstream file(token_file);
    if (!file || !std::getline(file, security.token) || security.token.empty()) {
      return Fail(Status::InvalidArgument("--token-file " + token_file +
                                          ": cannot be read, or its first line is empty"));
    }
  } else if (const char* token = std::getenv("VANTAGE_TOKEN"); token != nullptr) {
    security.token = token;
  }
  std::unique_ptr<Backend> backend;
  if (in_process) {
    backend = MakeInProcessBackend();
  } else {
    StatusOr<std::unique_ptr<Backend>> remote = MakeGrpcBackend(server, security);
    if (!remote.ok()) return Fail(remote.status());
    backend = std::move(*remote);
  }
  std::cout << "vantage-sim: " << config.object << " (" << mesh->triangles.size() << " triangles, "
            << config.size << " m), " << RobotKindName(config.robot.kind) << ", "
            << config.synthesis << " + " << config.metric << ", up to " << config.max_views
            << " views, "
            << (in_process ? std::string("in process, ray walk ") + RayWalkName(DefaultRayWalk())
                           : "server " + server)
            << "\n";
  bool announced = false;
  StatusOr<SimResult> result =
      RunReconstruction(config, *mesh, *backend, [&](const StepRecord& step, const SimConfig& c) {
        if (!announced && !backend->SessionId().empty()) {
          std::cout << "session " << backend->SessionId() << " (--resume it after a restart)\n";
        }
        announced = true;
        std::cout << ProgressLine(step, c) << "\n" << std::flush;
      });
  if (!result.ok()) return Fail(result.status());
  if (Status status = WriteReports(out, config, *result); !status.ok()) return Fail(status);
  if (Status status = backend->ExportModel(out + "/model.bt"); !status.ok()) return Fail(status);
  if (keep_session) {
    backend->Keep();
    std::cout << "session " << backend->SessionId() << " kept on the server\n";
  } else {
    backend->Close();
  }
  if (result->samples_on_table > 0) {
    std::printf("coverage leaves out the %zu of %zu surface samples resting on the table\n",
                result->samples_on_table, config.coverage_samples);
  }
  if (config.fly_paths) {
    const FlightFigures& flight = result->flight;
    const bool arm = config.robot.kind == RobotKind::kArm;
    std::printf(
        "flew %.2f m along %d paths (straight lines: %.2f m), %d moves without a path; "
        "to 95 %% coverage %.2f m; collisions with the true surface %d (least clearance %.3f m, "
        "%s radius %.2f m); the straight lines would have come nearer than that %d times (least "
        "clearance %.3f m)\n",
        flight.travelled_m, flight.paths, flight.straight_m, flight.straight_moves, flight.to_95_m,
        flight.collisions, flight.least_clearance, arm ? "link" : "body",
        arm ? config.link_radius : config.body_radius, flight.straight_collisions,
        flight.straight_least_clearance);
  }
  std::printf(
      "final coverage %.1f %% after %zu views (%s), %.1f s\nresults in %s: summary.json, "
      "coverage.csv, coverage.svg, model.bt\n",
      100.0 * result->steps.back().coverage, result->steps.size(), result->stop_reason.c_str(),
      result->total_s, out.c_str());
  return 0;
}
