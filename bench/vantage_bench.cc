// vantage-bench: the fast paths against the plain ones, both measured in the same run on the
// same input. 1. planning: the bunny scanned once, 320 view-sphere candidates, every metric,
// reference engine against fast; 2. integration: one 640 x 480 scan of the bunny,
// insertPointCloud against the dense path; 3. the peak heap of each; 4. on one thread, each stage
// per voxel visit (tracing with either engine, each metric's pass). The last line is one JSON
// object with plan_speedup_min, integrate_speedup, scores_identical and maps_identical.
//
// --scaling, --durability, --paths and --ray-stride run those benches instead (scaling.h,
// durability.h, paths.h, ray_stride.h).
// --quick shrinks everything (the ctest smoke run checks the equalities, not the speed);
// --metrics=a,b keeps those metrics; VANTAGE_BENCH_PHASES=1 prints each plan's phase timings.
#include <benchmark/benchmark.h>
#include <grpcpp/grpcpp.h>
#include <malloc.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <new>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "baseline.h"
#include "durability.h"
#include "heap.h"
#include "loop.h"
#include "paths.h"
#include "ray_stride.h"
#include "reconstruction.h"
#include "scaling.h"
#include "scenes.h"
#include "server.h"
#include "vantage/planner.h"
#include "vantage/registry.h"
#include "vantage/sim/objects.h"
#include "vantage/sim/range_simulator.h"
#include "vantage/synthesis.h"
#include "vantage/visibility.h"
#include "vantage/wire/conversions.h"

namespace {

using namespace vantage;
using bench::LoopFigures;
using bench::MeasureLoops;
using bench::PeakHeap;

struct Scene {
  std::string name;
  PartialModel model;
  Sensor sensor;
};

// Captures each benchmark's mean time per iteration (ms) while printing as usual.
class Recorder : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      ms[run.run_name.function_name] = run.GetAdjustedRealTime();  // the unit is set to ms
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> ms;
};

Scene ScanOnce(const sim::RangeSimulator& simulator, double resolution, int width, int height) {
  PartialModelConfig config;
  config.resolution = resolution;
  config.workspace = Box{Vec3(-0.25, -0.25, -0.25), Vec3(0.25, 0.25, 0.25)};
  Scene scene{"", PartialModel::Create(config).value(),
              Sensor(SensorConfig{width, height, 58, 45, 0.1, 3.0})};
  const Pose pose = LookAt(Vec3(1, 0, 0.3).normalized(), Vec3::Zero());
  std::vector<Vec3> points;
  for (const Vec3& p : simulator.Scan(scene.sensor, pose).points) points.push_back(pose * p);
  (void)scene.model.Integrate(points, pose.translation(), 3.0).value();
  char name[64];
  std::snprintf(name, sizeof(name), "%gcm_%dx%d", resolution * 100, width, height);
  scene.name = name;
  return scene;
}

// Every measured voxel of a has the same log-odds in b, and the other way round.
bool SameLeaves(const PartialModel& a, const PartialModel& b) {
  const KeyBox everything{*a.KeyOf(Vec3::Constant(-4)), *a.KeyOf(Vec3::Constant(4))};
  bool same = true;
  const auto check = [&](const PartialModel& x, const PartialModel& y) {
    x.ForEachLeaf(everything, [&](const KeyBox& extent, float log_odds) {
      for (int z = extent.min[2]; z <= extent.max[2] && same; ++z) {
        for (int yy = extent.min[1]; yy <= extent.max[1] && same; ++yy) {
          for (int xx = extent.min[0]; xx <= extent.max[0] && same; ++xx) {
            const VoxelKey key{std::uint16_t(xx), std::uint16_t(yy), std::uint16_t(z)};
            same = y.IsMeasured(key) && y.LogOdds(key) == log_odds;
          }
        }
      }
    });
  };
  check(a, b);
  check(b, a);
  return same;
}

struct VoxelStreamFigures {
  int edge = 0;
  unsigned long long voxels = 0, batches = 0, bytes = 0;
  long long peak_heap = 0, snapshot_heap = 0;
};

VoxelStreamFigures MeasureVoxelStream(const sim::RangeSimulator& simulator, int edge) {
  namespace v1 = ::vantage::v1;
  VoxelStreamFigures figures;
  figures.edge = edge;
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.threads = 2;
  auto server = server::VantageServer::Start(options).value();
  auto stub = v1::ViewPlanner::NewStub(server->InProcessChannel());
  SessionConfig config;
  config.model.resolution = 0.01;
  const double half = 0.5 * (edge - 1) * config.model.resolution;
  config.model.workspace = Box{Vec3::Constant(-half), Vec3::Constant(half)};
  config.sensor = SensorConfig{160, 120, 58, 45, 0.1, 3.0};
  v1::CreateSessionRequest create;
  wire::ToProto(config, create.mutable_config());
  v1::Session session;
  {
    grpc::ClientContext context;
    if (!stub->CreateSession(&context, create, &session).ok()) return figures;
  }
  const Pose pose = LookAt(Vec3(1.5, 0, 0.3), Vec3::Zero());
  Scan scan;
  scan.sensor_pose = pose;
  scan.points = simulator.Scan(Sensor(config.sensor), pose).points;
  v1::IntegrateScanRequest integrate;
  wire::ToProto(scan, &integrate);
  integrate.set_session_id(session.session_id());
  {
    grpc::ClientContext context;
    v1::IntegrateScanResponse response;
    if (!stub->IntegrateScan(&context, integrate, &response).ok()) return figures;
  }
  const PartialModel model = PartialModel::Create(config.model).value();
  figures.snapshot_heap = PeakHeap([&] { const WorkspaceGrid grid(model); });
  v1::GetVoxelsRequest request;
  request.set_session_id(session.session_id());
  request.add_classes(v1::VOXEL_CLASS_UNKNOWN);
  figures.peak_heap = PeakHeap([&] {
    grpc::ClientContext context;
    auto reader = stub->GetVoxels(&context, request);
    v1::VoxelBatch batch;
    while (reader->Read(&batch)) {
      ++figures.batches;
      figures.voxels += std::uint64_t(batch.classes_size());
      figures.bytes += batch.ByteSizeLong();
    }
    (void)reader->Finish();
  });
  return figures;
}

void PrintLoops(const std::vector<LoopFigures>& loops) {
  std::printf("\n%-46s %14s %10s %10s %9s\n", "loop per view (bunny, 64 views; fig unless said)",
              "integrate ms", "plan ms", "total ms", "coverage");
  for (const LoopFigures& loop : loops) {
    std::printf("%-46s %14.1f %10.1f %10.1f %8.1f%%\n", loop.name.c_str(), loop.integrate_ms,
                loop.plan_ms, loop.loop_ms(), 100 * loop.final_coverage);
  }
  // Each loop that also ran without clearing along its misses: what clearing costs.
  for (const LoopFigures& loop : loops) {
    for (const LoopFigures& hits : loops) {
      if (hits.name != loop.name + ", hits only") continue;
      std::printf("integration with misses against hits only, %s: %.1f / %.1f ms, %.2fx\n",
                  loop.name.c_str(), loop.integrate_ms, hits.integrate_ms,
                  loop.integrate_ms / hits.integrate_ms);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  bool scaling = false;
  bool durability = false;
  bool paths = false;
  bool ray_stride = false;
  bool server_overhead = false;
  bool loops_only = false;
  std::string scaling_out = "bench-scaling";
  std::string scaling_only;  // --only=a,b: those scaling series
  std::string only_metrics;  // --metrics=a,b: those metrics only (for profiling one)
  std::string baseline = VANTAGE_BENCH_BASELINE;  // --baseline=FILE: compared with (not --quick)
  std::string write_baseline;                     // --write-baseline=FILE
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "--scaling") == 0) {
      scaling = true;
    } else if (std::strcmp(argv[i], "--durability") == 0) {
      durability = true;
    } else if (std::strcmp(argv[i], "--paths") == 0) {
      paths = true;
    } else if (std::strcmp(argv[i], "--ray-stride") == 0) {
      ray_stride = true;
    } else if (std::strcmp(argv[i], "--loops") == 0) {
      loops_only = true;
    } else if (std::strcmp(argv[i], "--server-overhead") == 0) {
      server_overhead = true;
    } else if (std::strncmp(argv[i], "--out=", 6) == 0) {
      scaling_out = argv[i] + 6;
    } else if (std::strncmp(argv[i], "--only=", 7) == 0) {
      scaling_only = argv[i] + 7;
    } else if (std::strncmp(argv[i], "--baseline=", 11) == 0) {
      baseline = argv[i] + 11;
    } else if (std::strncmp(argv[i], "--write-baseline=", 17) == 0) {
      write_baseline = argv[i] + 17;
    } else if (std::strncmp(argv[i], "--metrics=", 10) == 0) {
      only_metrics = "," + std::string(argv[i] + 10) + ",";
    } else {
      args.push_back(argv[i]);
    }
  }
  int bench_argc = int(args.size());
  benchmark::Initialize(&bench_argc, args.data());
  std::printf("ray walk: %s (VANTAGE_RAY_WALK=scalar forces the portable one)\n",
              RayWalkName(DefaultRayWalk()));
  if (scaling) return bench::RunScaling({scaling_out, quick, scaling_only});
  if (durability) return bench::RunDurability(quick);
  if (paths) return bench::RunPaths(quick);
  if (ray_stride) return bench::RunRayStride(quick);
  if (loops_only) {  // --loops: only the loop rows, for profiling them
    const std::optional<sim::Mesh> mesh = bench::BenchMesh(quick);
    if (!mesh) return 1;
    PrintLoops(MeasureLoops(*mesh, quick));
    return 0;
  }
  if (server_overhead) {  // --server-overhead: only the demo's plan in process and through it
    const bench::ServerOverhead overhead = bench::MeasureServerOverhead(quick ? 2 : 9);
    std::printf("plan of the demo: in process %.1f ms, through the server %.1f ms\n",
                overhead.in_process_ms, overhead.through_server_ms);
    return std::isnan(overhead.through_server_ms) ? 1 : 0;
  }

  const std::optional<sim::Mesh> mesh = bench::BenchMesh(quick);
  if (!mesh) return 1;
  const sim::RangeSimulator simulator(*mesh);
  ThreadPool pool;
  const Planner planner(pool);
  const FreeFlyer robot;
  std::vector<Scene> scenes;
  if (quick) {
    scenes.push_back(ScanOnce(simulator, 0.02, 32, 24));
  } else {
    scenes.push_back(ScanOnce(simulator, 0.01, 128, 96));
    scenes.push_back(ScanOnce(simulator, 0.02, 64, 48));
  }
  const int candidates = quick ? 24 : 320;

  // 1. Planning.
  bool scores_identical = true;
  std::map<std::string, std::uint64_t> visits;
  std::map<std::string, long long> plan_heap;
  std::vector<MetricInfo> metrics;
  for (const MetricInfo& metric : RegisteredMetrics()) {
    if (only_metrics.empty() || only_metrics.find("," + metric.name + ",") != std::string::npos) {
      metrics.push_back(metric);
    }
  }
  for (const Scene& scene : scenes) {
    for (const MetricInfo& metric : metrics) {
      PlanRequest request;
      request.synthesis = "view_sphere";
      request.synthesis_params = {{"count", std::to_string(candidates)}, {"radius", "1.0"}};
      request.metric = metric.name;
      request.top_k = candidates;
      std::vector<double> scores[2];
      for (const EngineKind engine : {EngineKind::kReference, EngineKind::kFast}) {
        request.engine = engine;
        const std::string name =
            "plan/" + scene.name + "/" + metric.name + "/" + EngineKindName(engine);
        const PlanResult result = planner.Plan(scene.model, scene.sensor, robot, request).value();
        visits[name] = result.voxel_visits;
        if (std::getenv("VANTAGE_BENCH_PHASES") != nullptr) {
          std::fprintf(stderr, "%s: snapshot %.1f ms, synthesis %.1f ms, evaluation %.1f ms\n",
                       name.c_str(), result.timings.snapshot_ms, result.timings.synthesis_ms,
                       result.timings.evaluation_ms);
        }
        for (const ScoredView& view : result.views) {
          scores[engine == EngineKind::kFast].push_back(view.score);
        }
        plan_heap[name] =
            PeakHeap([&] { (void)planner.Plan(scene.model, scene.sensor, robot, request); });
        benchmark::RegisterBenchmark(
            name.c_str(),
            [&planner, &scene, &robot, request](benchmark::State& state) {
              for (auto _ : state) {
                benchmark::DoNotOptimize(planner.Plan(scene.model, scene.sensor, robot, request));
              }
            })
            ->Unit(benchmark::kMillisecond)
            ->Iterations(engine == EngineKind::kReference ? 1 : 3)
            ->UseRealTime();
      }
      scores_identical = scores_identical && scores[0] == scores[1];
    }
  }

  // 2. Integration: one 640 x 480 scan from 1 m at 1 cm.
  PartialModelConfig config;
  config.resolution = quick ? 0.02 : 0.01;
  // OctoMap's update, so that the plain path is insertPointCloud itself.
  config.surface_update = SurfaceUpdate::kOctomap;
  const Sensor camera(quick ? SensorConfig{64, 48, 58, 45, 0.1, 3.0}
                            : SensorConfig{640, 480, 58, 45, 0.1, 3.0});
  const Pose pose = LookAt(Vec3(1, 0, 0.3).normalized(), Vec3::Zero());
  std::vector<Vec3> cloud;
  for (const Vec3& p : simulator.Scan(camera, pose).points) cloud.push_back(pose * p);
  const auto integrate = [&](bool dense) {
    PartialModel model = PartialModel::Create(config).value();
    IntegrationOptions options;
    options.dense = dense;
    options.pool = &pool;
    options.region = IntegrationRegion::kEverywhere;  // the whole OctoMap, as insertPointCloud
    (void)model.Integrate(cloud, pose.translation(), 3.0, options).value();
    return model;
  };
  // The same scan with its rays without a return, as misses, clipped to the workspace (a session's
  // default): the loop's integration.
  std::vector<Vec3> misses;
  for (const Vec3& d : simulator.Scan(camera, pose).no_returns) misses.push_back(pose.linear() * d);
  // A session's default surface update (keep), and OctoMap's beside it: what keeping costs; and
  // the misses walked instead of covered (IntegrationOptions::miss_marking).
  for (const auto& [update, marking] : std::vector<std::pair<SurfaceUpdate, MissMarking>>{
           {SurfaceUpdate::kKeep, MissMarking::kAuto},
           {SurfaceUpdate::kOctomap, MissMarking::kAuto},
           {SurfaceUpdate::kKeep, MissMarking::kWalk}}) {
    PartialModelConfig session_model = config;
    session_model.workspace = Box{Vec3::Constant(-0.25), Vec3::Constant(0.25)};
    session_model.surface_update = update;
    const auto integrate_with_misses = [&, session_model, marking = marking] {
      PartialModel model = PartialModel::Create(session_model).value();
      IntegrationOptions options;
      options.pool = &pool;
      options.miss_marking = marking;
      (void)model.Integrate(cloud, misses, pose.translation(), 3.0, options).value();
      return model;
    };
    benchmark::RegisterBenchmark(
        marking == MissMarking::kWalk    ? "integrate/clipped_with_misses_walked"
        : update == SurfaceUpdate::kKeep ? "integrate/clipped_with_misses"
                                         : "integrate/clipped_with_misses_octomap_update",
        [integrate_with_misses](benchmark::State& state) {
          for (auto _ : state) benchmark::DoNotOptimize(integrate_with_misses());
        })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(quick ? 1 : 3)
        ->UseRealTime();
  }
  const PartialModel plain_map = integrate(false);
  const PartialModel dense_map = integrate(true);
  const bool maps_identical = SameLeaves(plain_map, dense_map);
  const long long plain_heap = PeakHeap([&] { (void)integrate(false); });
  const long long dense_heap = PeakHeap([&] { (void)integrate(true); });
  for (const bool dense : {false, true}) {
    benchmark::RegisterBenchmark(dense ? "integrate/dense" : "integrate/insertPointCloud",
                                 [&integrate, dense](benchmark::State& state) {
                                   for (auto _ : state) benchmark::DoNotOptimize(integrate(dense));
                                 })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(quick ? 1 : 3)
        ->UseRealTime();
  }

  // 3. Stages, on one thread: tracing the 320 views with each engine, and each metric's Score on
  // fast traces of the first 16 views; reported per voxel visit.
  const Scene& stage_scene = scenes.front();
  const WorkspaceGrid stage_grid(stage_scene.model);
  const SynthesisContext synthesis_context{stage_scene.model, stage_grid, stage_scene.sensor, robot,
                                           stage_scene.model.config().workspace.Center()};
  const std::vector<Pose> poses =
      MakeSynthesisMethod("view_sphere", {{"count", std::to_string(candidates)}})
          .value()
          ->Generate(synthesis_context, {})
          .value();
  std::map<std::string, double> stage_visits;  // visits per iteration of each stage benchmark
  for (const EngineKind kind : {EngineKind::kReference, EngineKind::kFast}) {
    const std::string name = std::string("stage/trace/") + EngineKindName(kind);
    std::shared_ptr<VisibilityEngine> engine =
        MakeEngine(kind, stage_grid, stage_scene.sensor).value();
    ViewTrace first_pass;
    for (const Pose& view_pose : poses) {
      engine->Trace(view_pose, &first_pass);
      stage_visits[name] += double(first_pass.voxels.size());
    }
    benchmark::RegisterBenchmark(name.c_str(),
                                 [engine, &poses](benchmark::State& state) {
                                   ViewTrace trace;
                                   for (auto _ : state) {
                                     for (const Pose& view_pose : poses)
                                       engine->Trace(view_pose, &trace);
                                     benchmark::DoNotOptimize(trace.voxels.data());
                                   }
                                 })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(kind == EngineKind::kReference ? 1 : 3)
        ->UseRealTime();
  }
  auto stage_traces =
      std::make_shared<std::vector<ViewTrace>>(std::min<std::size_t>(16, poses.size()));
  {
    const FastEngine engine(stage_grid, stage_scene.sensor);
    for (std::size_t i = 0; i < stage_traces->size(); ++i)
      engine.Trace(poses[i], &(*stage_traces)[i]);
  }
  const EvaluationContext stage_context{stage_grid, stage_scene.sensor,
                                        stage_scene.model.config().band};
  for (const MetricInfo& info : metrics) {
    const std::string name = "stage/score/" + info.name;
    std::shared_ptr<Metric> metric = MakeMetric(info.name, {}).value();
    (void)metric->Prepare(stage_context, {});
    for (const ViewTrace& trace : *stage_traces) stage_visits[name] += double(trace.voxels.size());
    benchmark::RegisterBenchmark(
        name.c_str(),
        [metric, stage_traces, &stage_context, &stage_grid](benchmark::State& state) {
          VoxelMarks marks(stage_grid.size());
          for (auto _ : state) {
            for (const ViewTrace& trace : *stage_traces) {
              marks.Reset();
              benchmark::DoNotOptimize(metric->Score(trace, stage_context, marks));
            }
          }
        })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3)
        ->UseRealTime();
  }

  Recorder recorder;
  benchmark::RunSpecifiedBenchmarks(&recorder);

  // 4. A GetVoxels stream of every unknown voxel of a full 256^3 workspace (64^3 with --quick)
  // through the server: its batches are made as the client takes them, so the heap holds the
  // snapshot and a batch, not the answer.
  spdlog::set_level(spdlog::level::warn);  // the servers' call lines would drown the tables
  const VoxelStreamFigures voxels = MeasureVoxelStream(simulator, quick ? 64 : 256);
  // 7. View sets: the distinct unknown voxels k views see together, the independent top k
  // against the greedy set, on the bunny scanned once (the first scene).
  struct SetFigures {
    std::string metric;
    int k;
    std::size_t independent, greedy;
  };
  std::vector<SetFigures> sets;
  {
    const WorkspaceGrid grid(stage_scene.model);
    const auto engine = MakeEngine(EngineKind::kFast, grid, stage_scene.sensor).value();
    const auto distinct_unknown = [&](const PlanResult& result) {
      std::set<std::uint32_t> unknown;
      ViewTrace trace;
      for (const ScoredView& view : result.views) {
        engine->Trace(view.view.sensor_pose, &trace);
        for (const TracedVoxel& voxel : trace.voxels) {
          if (voxel.voxel_class == VoxelClass::kUnknown) unknown.insert(voxel.index);
        }
      }
      return unknown.size();
    };
    for (const char* metric : {"fig", "vuv"}) {
      for (const int k : {3, 5, 10}) {
        PlanRequest request;
        request.synthesis = "view_sphere";
        request.synthesis_params = {{"count", std::to_string(candidates)}, {"radius", "1.0"}};
        request.metric = metric;
        request.top_k = std::uint32_t(k);
        const PlanResult independent =
            planner.Plan(stage_scene.model, stage_scene.sensor, robot, request).value();
        request.selection = Selection::kGreedySet;
        const PlanResult greedy =
            planner.Plan(stage_scene.model, stage_scene.sensor, robot, request).value();
        sets.push_back({metric, k, distinct_unknown(independent), distinct_unknown(greedy)});
      }
    }
  }

  // 5. The loop, and 6. a plan through the server against the same plan in process.
  const std::vector<LoopFigures> loops = MeasureLoops(*mesh, quick);
  const bench::ServerOverhead overhead = bench::MeasureServerOverhead(quick ? 2 : 9);

  std::printf("\n%s, one thread, ns per voxel visit:\n", stage_scene.name.c_str());
  for (const auto& [name, count] : stage_visits) {
    std::printf("  %-34s %8.2f ns  (%.3g visits)\n", name.c_str(), recorder.ms[name] * 1e6 / count,
                count);
  }

  // The table.
  std::printf("\n%-46s %12s %12s %9s %14s %14s\n", "plan (320 view-sphere candidates)",
              "reference ms", "fast ms", "speedup", "fast visits/s", "heap ref/fast");
  double plan_speedup_min = 1e300;
  for (const Scene& scene : scenes) {
    for (const MetricInfo& metric : metrics) {
      const std::string base = "plan/" + scene.name + "/" + metric.name + "/";
      const double reference = recorder.ms[base + "reference"];
      const double fast = recorder.ms[base + "fast"];
      const double speedup = reference / fast;
      plan_speedup_min = std::min(plan_speedup_min, speedup);
      std::printf("%-46s %12.1f %12.2f %8.1fx %14.3g %6.1f/%.1f MB\n",
                  (scene.name + " " + metric.name).c_str(), reference, fast, speedup,
                  double(visits[base + "fast"]) / (fast / 1000.0),
                  double(plan_heap[base + "reference"]) / 1e6,
                  double(plan_heap[base + "fast"]) / 1e6);
    }
  }
  if (metrics.empty()) plan_speedup_min = 0;  // --metrics kept none: nothing was planned
  const double plain_ms = recorder.ms["integrate/insertPointCloud"];
  const double dense_ms = recorder.ms["integrate/dense"];
  std::printf(
      "\nintegrate %zu points (%dx%d at %g cm): insertPointCloud %.1f ms, dense %.1f ms, "
      "speedup %.1fx, heap %.1f / %.1f MB, leaf-by-leaf equal: %s\n",
      cloud.size(), camera.config().width, camera.config().height, config.resolution * 100,
      plain_ms, dense_ms, plain_ms / dense_ms, double(plain_heap) / 1e6, double(dense_heap) / 1e6,
      maps_identical ? "yes" : "no");
  const double misses_ms = recorder.ms["integrate/clipped_with_misses"];
  std::printf(
      "integrate the same scan with its %zu misses, clipped to the workspace: %.1f ms, %.2fx the "
      "hits-only dense path (every miss walked: %.1f ms)\n",
      misses.size(), misses_ms, misses_ms / dense_ms,
      recorder.ms["integrate/clipped_with_misses_walked"]);
  std::printf("\n%s, %d view-sphere candidates: distinct unknown voxels the k views see\n",
              stage_scene.name.c_str(), candidates);
  for (const SetFigures& set : sets) {
    std::printf(
        "  %-4s k = %2d: independent top k %8zu, greedy set %8zu (%+.1f %%)\n", set.metric.c_str(),
        set.k, set.independent, set.greedy,
        100.0 * (double(set.greedy) / double(std::max<std::size_t>(1, set.independent)) - 1.0));
  }
  PrintLoops(loops);
  std::printf("loop speedup at the demo's settings: %.1fx\n",
              loops[0].loop_ms() / loops[1].loop_ms());
  std::printf(
      "plan of the demo (64 candidates, 160x120, 1 cm): in process %.1f ms, through the server "
      "over loopback TCP %.1f ms, %.2fx\n\n",
      overhead.in_process_ms, overhead.through_server_ms,
      overhead.through_server_ms / overhead.in_process_ms);
  std::printf(
      "getvoxels %d^3 workspace: %llu voxels in %llu batches, %.1f MB streamed, peak heap growth "
      "%.1f MB (the snapshot alone %.1f MB)\n",
      voxels.edge, voxels.voxels, voxels.batches, double(voxels.bytes) / 1e6,
      double(voxels.peak_heap) / 1e6, double(voxels.snapshot_heap) / 1e6);
  std::printf(
      "{\"plan_speedup_min\": %.2f, \"integrate_speedup\": %.2f, \"scores_identical\": %s, "
      "\"maps_identical\": %s, \"threads\": %zu, \"ray_walk\": \"%s\", "
      "\"getvoxels_peak_heap_mb\": %.1f, \"getvoxels_streamed_mb\": %.1f, "
      "\"loop_ms_per_view\": %.1f, \"loop_ms_per_view_before\": %.1f, "
      "\"integrate_ms_per_scan\": %.2f, \"server_plan_ratio\": %.2f}\n",
      plan_speedup_min, plain_ms / dense_ms, scores_identical ? "true" : "false",
      maps_identical ? "true" : "false", pool.slots(), RayWalkName(DefaultRayWalk()),
      double(voxels.peak_heap) / 1e6, double(voxels.bytes) / 1e6, loops[1].loop_ms(),
      loops[0].loop_ms(), misses_ms, overhead.through_server_ms / overhead.in_process_ms);
  // Every time measured, for the baseline: the benchmarks', the loop's and the server's.
  bench::Figures figures = recorder.ms;
  for (const LoopFigures& loop : loops) {
    figures["loop/" + loop.name + "/integrate"] = loop.integrate_ms;
    figures["loop/" + loop.name + "/plan"] = loop.plan_ms;
  }
  figures["server/plan_in_process"] = overhead.in_process_ms;
  figures["server/plan_through_server"] = overhead.through_server_ms;
  if (!quick) bench::CompareWithBaseline(baseline, figures);
  if (!write_baseline.empty()) {
    char machine[160];
    std::snprintf(machine, sizeof(machine), "%zu threads, ray walk %s", pool.slots(),
                  RayWalkName(DefaultRayWalk()));
    if (!bench::WriteBaseline(write_baseline, figures, machine)) return 1;
  }
  return scores_identical && maps_identical ? 0 : 1;
}
