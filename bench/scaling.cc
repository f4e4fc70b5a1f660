#include "scaling.h"

#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "heap.h"
#include "scenes.h"
#include "server.h"
#include "vantage/planner.h"
#include "vantage/session.h"
#include "vantage/sim/objects.h"
#include "vantage/sim/range_simulator.h"
#include "vantage/v1/planner.grpc.pb.h"
#include "vantage/wire/conversions.h"
#include "vantage/workspace_grid.h"

namespace vantage::bench {
namespace {

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

// One measurement: a table (first column the x value) and the plot of one column against x.
struct Series {
  Series(std::string name_in, std::string title_in)
      : name(std::move(name_in)), title(std::move(title_in)) {}

  std::string name;   // file name stem
  std::string title;  // of the table and the plot
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::pair<double, double>> points;  // the plot
  std::string x_label, y_label;
  bool log_x = true, log_y = true;
};

std::string Markdown(const Series& series) {
  std::ostringstream out;
  out << "**" << series.title << "**\n\n|";
  for (const std::string& column : series.columns) out << " " << column << " |";
  out << "\n|";
  for (std::size_t i = 0; i < series.columns.size(); ++i) out << (i == 0 ? " --- |" : " ---: |");
  out << "\n";
  for (const auto& row : series.rows) {
    out << "|";
    for (const std::string& cell : row) out << " " << cell << " |";
    out << "\n";
  }
  return out.str();
}

// A line plot with axes and ticks at powers of ten (or evenly, linear).
std::string PlotSvg(const Series& series) {
  const int width = 640, height = 400, left = 70, right = 20, top = 40, bottom = 50;
  const double plot_w = width - left - right, plot_h = height - top - bottom;
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  for (const auto& [x, y] : series.points) {
    x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
    y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  }
  const auto scale = [](double v, bool log) { return log ? std::log10(std::max(v, 1e-12)) : v; };
  double sx_lo = scale(x_lo, series.log_x), sx_hi = scale(x_hi, series.log_x);
  double sy_lo = scale(y_lo, series.log_y), sy_hi = scale(y_hi, series.log_y);
  if (series.log_y) sy_lo = std::floor(sy_lo), sy_hi = std::ceil(sy_hi);
  if (!series.log_y) sy_lo = 0, sy_hi = sy_hi * 1.1;
  if (sx_hi <= sx_lo) sx_hi = sx_lo + 1;
  if (sy_hi <= sy_lo) sy_hi = sy_lo + 1;
  const auto px = [&](double x) {
    return left + plot_w * (scale(x, series.log_x) - sx_lo) / (sx_hi - sx_lo);
  };
  const auto py = [&](double y) {
    return top + plot_h * (1 - (scale(y, series.log_y) - sy_lo) / (sy_hi - sy_lo));
  };
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
         "fill='white'/>\n<text x='"
      << left << "' y='24' font-size='14'>" << series.title << "</text>\n<rect x='" << left
      << "' y='" << top << "' width='" << plot_w << "' height='" << plot_h
      << "' fill='none' stroke='black'/>\n";
  // y ticks: powers of ten (log) or five steps (linear).
  for (int i = 0; i <= (series.log_y ? int(sy_hi - sy_lo) : 5); ++i) {
    const double value =
        series.log_y ? std::pow(10.0, sy_lo + i) : sy_lo + (sy_hi - sy_lo) * i / 5.0;
    const double y = py(value);
    svg << "<line x1='" << left << "' y1='" << y << "' x2='" << left + plot_w << "' y2='" << y
        << "' stroke='#ddd'/><text x='" << left - 6 << "' y='" << y + 4 << "' text-anchor='end'>"
        << Format(value < 10 ? "%.3g" : "%.0f", value) << "</text>\n";
  }
  for (const auto& [x, y] : series.points) {
    svg << "<text x='" << px(x) << "' y='" << top + plot_h + 16 << "' text-anchor='middle'>"
        << Format("%.4g", x) << "</text>\n";
  }
  svg << "<text x='" << left + plot_w / 2 << "' y='" << height - 10 << "' text-anchor='middle'>"
      << series.x_label << "</text>\n<text x='14' y='" << top + plot_h / 2
      << "' transform='rotate(-90 14 " << top + plot_h / 2 << ")' text-anchor='middle'>"
      << series.y_label << "</text>\n<polyline fill='none' "
      << "stroke='#1f77b4' stroke-width='2' points='";
  for (const auto& [x, y] : series.points) svg << px(x) << "," << py(y) << " ";
  svg << "'/>\n";
  for (const auto& [x, y] : series.points) {
    svg << "<circle cx='" << px(x) << "' cy='" << py(y) << "' r='3' fill='#1f77b4'/>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

// A session around the bunny (0.4 m, at the origin) scanned once from 1 m, misses cleared.
struct Scene {
  SessionConfig config;
  std::optional<PlanningSession> session;
};

PlanningSession ScannedSession(const sim::RangeSimulator& simulator, const SessionConfig& config,
                               ThreadPool& pool) {
  PlanningSession session = PlanningSession::Create(config).value();
  IntegrationOptions options;
  options.pool = &pool;
  (void)session.Integrate(BunnyScan(simulator, config, kFirstView), options).value();
  return session;
}

PlanRequest ViewSphere(int count, double radius) {
  PlanRequest request;
  request.metric = "fig";  // as the tables and the baseline were measured
  request.ray_stride = 1;  // every ray: the tables measure what the rays cost
  request.synthesis_params = {{"count", std::to_string(count)}, {"radius", Format("%.3f", radius)}};
  request.top_k = 1;
  return request;
}

class Scaling {
 public:
  Scaling(const sim::RangeSimulator& simulator, bool quick)
      : simulator_(simulator), quick_(quick), planner_(pool_) {}

  Series Candidates() {
    Series s{"plan_vs_candidates", "Plan time against candidates (1 cm, 160x120 rays, fig)"};
    s.columns = {"candidates", "plan ms", "ms per candidate"};
    s.x_label = "view-sphere candidates", s.y_label = "plan ms";
    const PlanningSession session =
        ScannedSession(simulator_, MakeConfig(0.01, 0.6, 160, 120), pool_);
    for (const int count :
         quick_ ? std::vector<int>{16, 64} : std::vector<int>{16, 64, 256, 1024, 4096}) {
      const double ms = PlanMs(session, ViewSphere(count, 1.0));
      s.rows.push_back({std::to_string(count), Format("%.1f", ms), Format("%.2f", ms / count)});
      s.points.emplace_back(count, ms);
    }
    return s;
  }

  Series Rays() {
    Series s{"plan_vs_rays", "Plan time against rays per view (1 cm, 64 candidates, fig)"};
    s.columns = {"rays", "plan ms, whole views", "plan ms, chunks",
                 "ns per ray and candidate, whole", "ns per ray and candidate, chunks"};
    s.x_label = "rays per view", s.y_label = "plan ms (chunks)";
    const std::vector<std::pair<int, int>> sizes =
        quick_ ? std::vector<std::pair<int, int>>{{80, 60}, {160, 120}}
               : std::vector<std::pair<int, int>>{{80, 60}, {160, 120}, {320, 240}, {640, 480}};
    for (const auto& [width, height] : sizes) {
      const PlanningSession session =
          ScannedSession(simulator_, MakeConfig(0.01, 0.6, width, height), pool_);
      // Each view's trace held whole before the metric reads it, as before chunks (chunk_rays 0),
      // and a chunk of rows at a time (the default), in one run.
      PlanRequest whole = ViewSphere(64, 1.0);
      whole.chunk_rays = 0;
      const double whole_ms = PlanMs(session, whole);
      const double ms = PlanMs(session, ViewSphere(64, 1.0));
      const double rays = double(width) * height;
      s.rows.push_back({std::to_string(width) + "x" + std::to_string(height),
                        Format("%.1f", whole_ms), Format("%.1f", ms),
                        Format("%.1f", whole_ms * 1e6 / (rays * 64)),
                        Format("%.1f", ms * 1e6 / (rays * 64))});
      s.points.emplace_back(rays, ms);
    }
    return s;
  }

  Series Resolution() {
    Series s{"plan_vs_resolution", "Plan time against resolution (0.6 m workspace, 160x120, 64)"};
    s.columns = {"resolution", "workspace voxels", "plan ms", "snapshot ms", "rebuilt ms"};
    s.x_label = "voxel edge (mm)", s.y_label = "plan ms";
    for (const double resolution : quick_ ? std::vector<double>{0.02, 0.01}
                                          : std::vector<double>{0.02, 0.01, 0.0075, 0.005}) {
      const PlanningSession session =
          ScannedSession(simulator_, MakeConfig(resolution, 0.6, 160, 120), pool_);
      double snapshot = 0;
      const double ms = PlanMs(session, ViewSphere(64, 1.0), &snapshot);
      s.rows.push_back({Format("%.1f mm", resolution * 1000),
                        Format("%.0f", std::pow(std::round(0.6 / resolution), 3)),
                        Format("%.1f", ms), Format("%.1f", snapshot),
                        Format("%.1f", RebuildMs(session.model()))});
      s.points.emplace_back(resolution * 1000, ms);
    }
    return s;
  }

  Series Edge() {
    Series s{"plan_vs_workspace", "Plan time against workspace edge (1 cm, 160x120, 64)"};
    s.columns = {"edge",    "workspace voxels", "voxel visits", "ns a visit",
                 "plan ms", "snapshot ms",      "rebuilt ms"};
    s.x_label = "workspace edge (m)", s.y_label = "plan ms";
    for (const double edge :
         quick_ ? std::vector<double>{0.6, 1.2} : std::vector<double>{0.6, 1.2, 1.8, 2.55}) {
      const PlanningSession session =
          ScannedSession(simulator_, MakeConfig(0.01, edge, 160, 120), pool_);
      double snapshot = 0;
      std::uint64_t visits = 0;
      // The candidates stay outside the box (inside, unknown space makes them infeasible).
      const double ms =
          PlanMs(session, ViewSphere(64, std::max(1.0, 0.9 * edge)), &snapshot, &visits);
      s.rows.push_back({Format("%.2f m", edge),
                        Format("%.0f", std::pow(std::round(edge / 0.01), 3)),
                        Format("%.1fM", double(visits) / 1e6),
                        Format("%.1f", ms * 1e6 / double(std::max<std::uint64_t>(visits, 1))),
                        Format("%.1f", ms), Format("%.1f", snapshot),
                        Format("%.1f", RebuildMs(session.model()))});
      s.points.emplace_back(edge, ms);
    }
    return s;
  }

  Series IntegrationPoints() {
    Series s{"integrate_vs_rays", "Integration time against rays per scan (1 cm, with misses)"};
    s.columns = {"rays",
                 "points",
                 "misses",
                 "integrate ms",
                 "without snapshot ms",
                 "hits only ms",
                 "misses against hits only"};
    s.x_label = "rays per scan", s.y_label = "integrate ms";
    const std::vector<std::pair<int, int>> sizes =
        quick_ ? std::vector<std::pair<int, int>>{{80, 60}, {160, 120}}
               : std::vector<std::pair<int, int>>{{80, 60}, {160, 120}, {320, 240}, {640, 480}};
    for (const auto& [width, height] : sizes) {
      const SessionConfig config = MakeConfig(0.01, 0.6, width, height);
      const Scan scan = BunnyScan(simulator_, config, kFirstView);
      const double ms = IntegrateMs(config, scan, /*keep_snapshot=*/true);
      Scan hits_only = scan;  // what clearing along the rays without a return costs
      hits_only.misses.clear();
      const double hits_ms = IntegrateMs(config, hits_only, /*keep_snapshot=*/true);
      s.rows.push_back({std::to_string(width) + "x" + std::to_string(height),
                        std::to_string(scan.points.size()), std::to_string(scan.misses.size()),
                        Format("%.2f", ms),
                        Format("%.2f", IntegrateMs(config, scan, /*keep_snapshot=*/false)),
                        Format("%.2f", hits_ms), Format("%.2fx", ms / hits_ms)});
      s.points.emplace_back(double(width) * height, ms);
    }
    return s;
  }

  Series IntegrationResolution() {
    Series s{"integrate_vs_resolution", "Integration time against resolution (640x480, misses)"};
    s.columns = {"resolution", "integrate ms", "without snapshot ms"};
    s.x_label = "voxel edge (mm)", s.y_label = "integrate ms";
    for (const double resolution : quick_ ? std::vector<double>{0.02, 0.01}
                                          : std::vector<double>{0.02, 0.01, 0.0075, 0.005}) {
      const SessionConfig config =
          MakeConfig(resolution, 0.6, quick_ ? 160 : 640, quick_ ? 120 : 480);
      const Scan scan = BunnyScan(simulator_, config, kFirstView);
      const double ms = IntegrateMs(config, scan, /*keep_snapshot=*/true);
      s.rows.push_back({Format("%.1f mm", resolution * 1000), Format("%.2f", ms),
                        Format("%.2f", IntegrateMs(config, scan, /*keep_snapshot=*/false))});
      s.points.emplace_back(resolution * 1000, ms);
    }
    return s;
  }

  Series Memory() {
    Series s{"memory_vs_resolution", "Memory of a session against resolution (0.6 m, one scan)"};
    s.columns = {"resolution", "octree MB", "session heap MB", "a plan's peak heap MB, whole views",
                 "a plan's peak heap MB, chunks"};
    s.x_label = "voxel edge (mm)", s.y_label = "session heap MB";
    for (const double resolution : quick_ ? std::vector<double>{0.02, 0.01}
                                          : std::vector<double>{0.02, 0.01, 0.005, 0.0025}) {
      const SessionConfig config = MakeConfig(resolution, 0.6, 640, 480);
      std::optional<PlanningSession> session;
      const long long before = HeapNow();
      session.emplace(ScannedSession(simulator_, config, pool_));
      const long long session_bytes = HeapNow() - before;
      PlanRequest whole = ViewSphere(64, 1.0);
      whole.chunk_rays = 0;       // each view's trace held whole, as before chunks
      planner_.ReleaseScratch();  // what earlier plans kept is not this plan's
      const long long whole_heap = PeakHeap([&] {
        (void)planner_.Plan(session->model(), session->sensor(), session->robot(), whole);
      });
      // The walk's and the planner's kept buffers go first, so the chunked plan's peak is its own.
      planner_.ReleaseScratch();
      const long long plan_heap = PeakHeap([&] {
        (void)planner_.Plan(session->model(), session->sensor(), session->robot(),
                            ViewSphere(64, 1.0));
      });
      const double tree_mb = double(session->model().Stats().memory_bytes) / 1e6;
      s.rows.push_back({Format("%.1f mm", resolution * 1000), Format("%.1f", tree_mb),
                        Format("%.1f", double(session_bytes) / 1e6),
                        Format("%.1f", double(whole_heap) / 1e6),
                        Format("%.1f", double(plan_heap) / 1e6)});
      s.points.emplace_back(resolution * 1000, double(session_bytes) / 1e6);
    }
    return s;
  }

  // Clients on their own sessions plan in a loop through the server over loopback TCP.
  Series Concurrency() {
    Series s{"throughput_vs_sessions",
             "Plans through the server against concurrent sessions (1 cm, 160x120, 64)"};
    s.columns = {"sessions", "plans/s", "p50 ms", "p99 ms"};
    s.x_label = "concurrent sessions", s.y_label = "p99 plan ms";
    server::ServerOptions options;
    options.listen = "127.0.0.1:0";
    auto server = server::VantageServer::Start(options).value();
    const std::string address = "127.0.0.1:" + std::to_string(server->port());
    const SessionConfig config = MakeConfig(0.01, 0.6, 160, 120);
    v1::IntegrateScanRequest scan;
    wire::ToProto(BunnyScan(simulator_, config, kFirstView), &scan);
    v1::PlanViewsRequest plan;
    wire::ToProto(ViewSphere(64, 1.0), StopCriteria{}, &plan);
    const double seconds = quick_ ? 0.5 : 4.0;
    for (const int sessions :
         quick_ ? std::vector<int>{1, 2} : std::vector<int>{1, 2, 4, 8, 16, 32}) {
      std::vector<std::vector<double>> latencies{std::size_t(sessions)};
      std::vector<std::thread> clients;
      const Clock::time_point start = Clock::now();
      for (int c = 0; c < sessions; ++c) {
        clients.emplace_back([&, c] {
          auto stub = v1::ViewPlanner::NewStub(
              grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
          v1::CreateSessionRequest create;
          wire::ToProto(config, create.mutable_config());
          v1::Session session;
          {
            grpc::ClientContext context;
            if (!stub->CreateSession(&context, create, &session).ok()) return;
          }
          v1::IntegrateScanRequest mine = scan;
          mine.set_session_id(session.session_id());
          {
            grpc::ClientContext context;
            v1::IntegrateScanResponse response;
            if (!stub->IntegrateScan(&context, mine, &response).ok()) return;
          }
          v1::PlanViewsRequest request = plan;
          request.set_session_id(session.session_id());
          while (MillisecondsSince(start) < seconds * 1000) {
            grpc::ClientContext context;
            v1::PlanViewsResponse response;
            const Clock::time_point sent = Clock::now();
            if (!stub->PlanViews(&context, request, &response).ok()) return;
            latencies[std::size_t(c)].push_back(MillisecondsSince(sent));
          }
          grpc::ClientContext context;
          v1::DeleteSessionRequest remove;
          remove.set_session_id(session.session_id());
          v1::DeleteSessionResponse removed;
          (void)stub->DeleteSession(&context, remove, &removed);
        });
      }
      for (std::thread& client : clients) client.join();
      const double elapsed_s = MillisecondsSince(start) / 1000;
      std::vector<double> all;
      for (const auto& mine : latencies) all.insert(all.end(), mine.begin(), mine.end());
      std::sort(all.begin(), all.end());
      if (all.empty()) return s;
      const double p50 = all[all.size() / 2];
      const double p99 = all[std::min(all.size() - 1, std::size_t(0.99 * double(all.size())))];
      s.rows.push_back({std::to_string(sessions), Format("%.1f", double(all.size()) / elapsed_s),
                        Format("%.1f", p50), Format("%.1f", p99)});
      s.points.emplace_back(sessions, p99);
    }
    return s;
  }

 private:
  double PlanMs(const PlanningSession& session, const PlanRequest& request,
                double* snapshot_ms = nullptr, std::uint64_t* voxel_visits = nullptr) {
    double snapshot = 0;
    std::uint64_t visits = 0;
    const double ms = MedianMs(quick_ ? 1 : 3, [&] {
      const PlanResult result =
          planner_.Plan(session.model(), session.sensor(), session.robot(), request).value();
      snapshot = result.timings.snapshot_ms;
      visits = result.voxel_visits;
    });
    if (snapshot_ms) *snapshot_ms = snapshot;
    if (voxel_visits) *voxel_visits = visits;
    return ms;
  }

  // What a plan's snapshot cost when it was made from the tree for every plan.
  double RebuildMs(const PartialModel& model) {
    return MedianMs(quick_ ? 1 : 3, [&] { const WorkspaceCells cells(model); });
  }

  // The median time of integrating `scan` into a new model (as a session's: keeping its snapshot
  // up to date, or not).
  double IntegrateMs(const SessionConfig& config, const Scan& scan, bool keep_snapshot) {
    const PlanningSession session = PlanningSession::Create(config).value();
    const PreparedScan prepared = session.Prepare(scan).value();
    std::vector<double> times;
    for (int run = 0; run < (quick_ ? 1 : 5); ++run) {
      PartialModel model = PartialModel::Create(config.model).value();
      if (keep_snapshot) model.KeepSnapshot();
      IntegrationOptions options;
      options.pool = &pool_;
      const Clock::time_point start = Clock::now();
      (void)model
          .Integrate(prepared.points, prepared.misses, prepared.origin, prepared.max_range, options)
          .value();
      times.push_back(MillisecondsSince(start));
    }
    std::sort(times.begin(), times.end());
    return times[times.size() / 2];
  }

  const sim::RangeSimulator& simulator_;
  const bool quick_;
  ThreadPool pool_;
  Planner planner_;
};

}  // namespace

ServerOverhead MeasureServerOverhead(int runs) {
  spdlog::set_level(spdlog::level::warn);
  ServerOverhead overhead;
  StatusOr<sim::Mesh> mesh = sim::LoadObject("bunny", 0.4);
  if (!mesh.ok()) return overhead;
  const sim::RangeSimulator simulator(*mesh);
  const SessionConfig config = MakeConfig(0.01, 0.6, 160, 120);
  const Scan scan = BunnyScan(simulator, config, kFirstView);
  const PlanRequest request = ViewSphere(64, 1.0);
  {
    ThreadPool pool;  // as the server's: one thread per core, with the caller
    const Planner planner(pool);
    PlanningSession session = PlanningSession::Create(config).value();
    IntegrationOptions options;
    options.pool = &pool;
    (void)session.Integrate(scan, options).value();
    overhead.in_process_ms = MedianMs(runs, [&] {
      (void)planner.Plan(session.model(), session.sensor(), session.robot(), request).value();
    });
  }
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  auto server = server::VantageServer::Start(options).value();
  auto stub = v1::ViewPlanner::NewStub(grpc::CreateChannel(
      "127.0.0.1:" + std::to_string(server->port()), grpc::InsecureChannelCredentials()));
  v1::CreateSessionRequest create;
  wire::ToProto(config, create.mutable_config());
  v1::Session session;
  {
    grpc::ClientContext context;
    if (!stub->CreateSession(&context, create, &session).ok()) return overhead;
  }
  v1::IntegrateScanRequest integrate;
  wire::ToProto(scan, &integrate);
  integrate.set_session_id(session.session_id());
  {
    grpc::ClientContext context;
    v1::IntegrateScanResponse response;
    if (!stub->IntegrateScan(&context, integrate, &response).ok()) return overhead;
  }
  v1::PlanViewsRequest plan;
  wire::ToProto(request, StopCriteria{}, &plan);
  plan.set_session_id(session.session_id());
  grpc::Status failed;
  overhead.through_server_ms = MedianMs(runs, [&] {
    grpc::ClientContext context;
    v1::PlanViewsResponse response;
    const grpc::Status status = stub->PlanViews(&context, plan, &response);
    if (!status.ok()) failed = status;
  });
  if (!failed.ok()) {  // a failed call's time is not a plan's
    std::fprintf(stderr, "vantage-bench: the plan through the server failed: %d %s\n",
                 int(failed.error_code()), failed.error_message().c_str());
    overhead.through_server_ms = std::nan("");
  }
  return overhead;
}

int RunScaling(const ScalingOptions& options) {
  spdlog::set_level(spdlog::level::warn);  // the servers' call lines would drown the tables
  const std::optional<sim::Mesh> mesh = BenchMesh(options.quick);
  if (!mesh) return 1;
  const sim::RangeSimulator simulator(*mesh);
  Scaling scaling(simulator, options.quick);
  std::error_code error;
  std::filesystem::create_directories(options.out_dir, error);
  if (error) {
    std::fprintf(stderr, "vantage-bench: cannot create %s\n", options.out_dir.c_str());
    return 1;
  }
  std::ofstream markdown(options.out_dir + "/scaling.md");
  const std::vector<std::pair<std::string, std::function<Series()>>> measurements = {
      {"plan_vs_candidates", [&] { return scaling.Candidates(); }},
      {"plan_vs_rays", [&] { return scaling.Rays(); }},
      {"plan_vs_resolution", [&] { return scaling.Resolution(); }},
      {"plan_vs_workspace", [&] { return scaling.Edge(); }},
      {"integrate_vs_rays", [&] { return scaling.IntegrationPoints(); }},
      {"integrate_vs_resolution", [&] { return scaling.IntegrationResolution(); }},
      {"throughput_vs_sessions", [&] { return scaling.Concurrency(); }},
      {"memory_vs_resolution", [&] { return scaling.Memory(); }}};
  for (const auto& [name, measure] : measurements) {
    if (!options.only.empty() &&
        ("," + options.only + ",").find("," + name + ",") == std::string::npos) {
      continue;
    }
    Series series = measure();
    if (series.points.empty()) return 1;
    const std::string table = Markdown(series);
    std::printf("%s\n", table.c_str());
    std::fflush(stdout);
    markdown << table << "\n![" << series.title << "](" << series.name << ".svg)\n\n";
    std::ofstream(options.out_dir + "/" + series.name + ".svg") << PlotSvg(series);
  }
  return markdown ? 0 : 1;
}

}  // namespace vantage::bench
