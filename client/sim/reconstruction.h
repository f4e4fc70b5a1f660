// The simulated reconstruction: a free-flyer sensor around a mesh, driven by the planner.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "backend.h"
#include "robot_setup.h"
#include "vantage/navigation.h"
#include "vantage/reconstructor.h"
#include "vantage/sim/mesh.h"

namespace vantage::sim_client {

struct SimConfig {
  std::string object = "bunny";
  double size = 0.4;  // longest side of the object (m)
  std::string synthesis = kDefaultSynthesis;
  ParamMap synthesis_params;
  // A metric name, or "random_views": each next view drawn at random on the view sphere.
  std::string metric = kDefaultMetric;
  ParamMap metric_params;
  int max_views = 12;
  std::uint64_t seed = 1;
  double resolution = 0.01;
  int width = 160;
  int height = 120;
  double horizontal_fov_deg = 58;
  double vertical_fov_deg = 45;
  double min_depth = 0.1;
  double max_depth = 3.0;
  double view_radius = 1.0;  // of the initial view (and of the random baseline's views)
  // The view sphere's radius when the synthesis parameters give none; 0: the planner fits it to
  // the workspace and the camera (view_sphere's default).
  double sphere_radius = 0;
  double noise_stddev = 0.0;
  // Rays without a return clear free space up to max depth (sent as misses).
  bool clear_misses = true;
  // Misses sent the old way instead: as points beyond the range, which clear out to the
  // workspace's farthest corner (for comparisons with the loop as it was).
  bool misses_as_points = false;
  // Where scans update the model: the workspace (the default), or the whole OctoMap.
  IntegrationRegion region = IntegrationRegion::kWorkspace;
  // How the session's model takes hits and misses on surface voxels.
  SurfaceUpdate surface_update = SurfaceUpdate::kKeep;
  // An OctoMap file (.bt or .ot) the session's model starts as.
  std::string prior_file;
  // A session of the server to go on with instead of a new one.
  std::string resume_session;
  double min_relative_information = 0.0;  // stop when the NBV's score falls below this share
  EngineKind engine = EngineKind::kFast;
  // Plans trace every ray_stride-th pixel of each row and column (0: the planner's choice).
  int ray_stride = 0;
  // Plans rank every candidate on every coarse_stride-th of those rays first and trace the best
  // `shortlist` with all of them (0: the planner's choice; 1: one pass).
  int coarse_stride = 0;
  int shortlist = kDefaultShortlist;
  // Views taken from each plan (a set of this many, visited in its order) before the next.
  int views_per_plan = 1;
  // How that set is chosen: greedy_set (any metric) or set_cover (fig, vuv).
  Selection set_selection = Selection::kGreedySet;
  // The robot that moves the sensor; an arm or a turntable puts the object on a table.
  SimRobot robot;
  std::size_t coverage_samples = 20000;
  double coverage_tolerance = 0;  // 0: the resolution
  // The free flyer flies the paths the planner returns (a navigation map in the session, a body of
  // body_radius), and every path is checked against the true scene with that radius.
  bool fly_paths = false;
  double body_radius = 0.15;
  // An arm's: the capsules that stand for its links, checked against the truth along their cores.
  double link_radius = 0.04;
  double navigation_resolution = 0.05;
  UnknownSpace unknown_space = UnknownSpace::kObstacle;
  // Boxes besides the object (a pole, a wall): sensed, mapped, and flown round (--obstacles).
  std::vector<Box> obstacles;
  // The free flyer's first view from a direction drawn by the seed (on the view sphere, looking
  // at the centre) instead of the fixed one.
  bool random_start = false;
  // The surface the whole view space sees (OracleVisibleVoxels): with it, each step also gives
  // the coverage of the samples near it.
  std::shared_ptr<const std::vector<Vec3>> oracle_voxels;
};

struct StepRecord {
  int view = 0;  // 1-based
  Pose sensor_pose;
  double score = 0;     // the planner's score of this view (0 for the first)
  double coverage = 0;  // after integrating it
  // Of the samples the oracle's views see (-1 without an oracle).
  double visible_coverage = -1;
  std::size_t points = 0;
  double scan_ms = 0;
  double integrate_ms = 0;
  double plan_ms = 0;       // the planner's own time for the plan that followed (0 after the last)
  double plan_wall_ms = 0;  // that plan's wall time through the backend
  double travelled_m = 0;   // the sensor's way to this view: the path flown, or the straight line
  bool flew_path = false;
  double straight_m = 0;      // the straight line to it
  double true_clearance = 0;  // the least distance of the path from the true surface (capped)
  std::vector<std::string> warnings;  // what the service warned of in this view's scan
};

// What the flown paths came to (fly_paths).
struct FlightFigures {
  double travelled_m = 0;  // in all
  double straight_m = 0;   // what straight lines between the same views would have been
  double to_90_m = -1;     // travelled when coverage first reached 90 % (-1: never)
  double to_95_m = -1;
  int paths = 0;                     // views reached along a path
  int straight_moves = 0;            // views reached without one (the plan gave none)
  int collisions = 0;                // paths that come nearer the true surface than the body radius
  double least_clearance = -1;       // over all paths (m; capped at 1 m)
  std::uint64_t unknown_voxels = 0;  // navigation voxels the paths crossed while unknown
  // The straight lines between the same views, for comparison: how many come nearer the true
  // surface than the body radius, and the least clearance among them.
  int straight_collisions = 0;
  double straight_least_clearance = -1;
};

struct SimResult {
  std::vector<StepRecord> steps;
  // Surface samples left out of the coverage: those within a voxel of the table top, below the
  // workspace (an arm or a turntable's scene).
  std::size_t samples_on_table = 0;
  // With an oracle: the share of the samples (off the table) that its views see at all.
  double visible_share = -1;
  std::string stop_reason;
  double total_s = 0;
  FlightFigures flight;
};

// The session vantage-sim makes for this object: its bounds with a margin as the workspace (from a
// voxel above the table for an arm or a turntable), the camera, the robot placed beside it.
SessionConfig MakeSessionConfig(const SimConfig& config, const sim::Mesh& mesh);

// Where the sensor starts: on the view sphere for the free flyer, at the table's zero for a
// turntable, looking at the object from above the arm's side for an arm.
StatusOr<View> InitialView(const SimConfig& config, const SessionConfig& session,
                           const Robot& robot);

// The synthesis parameters of the run's plans: config.synthesis_params, with the view sphere's
// radius sphere_radius when they give none and it is set.
ParamMap SynthesisParams(const SimConfig& config);

// One progress line per view.
using ProgressFn = std::function<void(const StepRecord&, const SimConfig&)>;

StatusOr<SimResult> RunReconstruction(const SimConfig& config, const sim::Mesh& mesh,
                                      Backend& backend, const ProgressFn& progress = {});

// k=v,... into the synthesis or the metric parameters: "synthesis.k" and "metric.k" say which;
// a bare key goes to whichever declares it. A key neither takes is invalid_argument, unless
// skip_undeclared (a comparison's pairs: each takes the keys it declares).
Status RouteParams(const std::string& text, SimConfig* config, bool skip_undeclared = false);

// The line printed per view: "view  3/12  score ...  coverage  71.2 %  plan ...".
std::string ProgressLine(const StepRecord& step, const SimConfig& config);

// DIR/summary.json, DIR/coverage.csv, DIR/coverage.svg (and the caller writes DIR/model.bt).
Status WriteReports(const std::string& dir, const SimConfig& config, const SimResult& result);

// A line plot of coverage (%) against views, one polyline per series, as SVG.
std::string CoverageSvg(const std::string& title,
                        const std::vector<std::pair<std::string, std::vector<double>>>& series,
                        int max_views);

}  // namespace vantage::sim_client
