#include "durability.h"

#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <optional>
#include <sstream>
#include <vector>

#include "scenes.h"
#include "server.h"
#include "state/state_store.h"
#include "vantage/sim/objects.h"
#include "vantage/v1/planner.grpc.pb.h"
#include "vantage/wire/conversions.h"

namespace vantage::bench {
namespace {

namespace fs = std::filesystem;

// Views around the bunny at 1 m, each a little higher or lower than the last.
std::vector<Pose> ViewsAround(int count) {
  std::vector<Pose> views;
  for (int i = 0; i < count; ++i) {
    const double angle = 2.0 * M_PI * i / count;
    views.push_back(
        LookAt(Vec3(std::cos(angle), std::sin(angle), 0.4 * std::sin(3.0 * angle)), Vec3::Zero()));
  }
  return views;
}

std::vector<v1::IntegrateScanRequest> Requests(const sim::RangeSimulator& simulator,
                                               const SessionConfig& config, int count) {
  std::vector<v1::IntegrateScanRequest> requests;
  for (const Pose& pose : ViewsAround(count)) {
    requests.emplace_back();
    wire::ToProto(BunnyScan(simulator, config, pose), &requests.back());
    requests.back().set_sequence(requests.size());
  }
  return requests;
}

std::string FreshDir(const std::string& name) {
  const std::string dir =
      (fs::temp_directory_path() / ("vantage-bench-state-" + std::to_string(getpid()) + "-" + name))
          .string();
  fs::remove_all(dir);
  return dir;
}

std::uint64_t FolderBytes(const std::string& dir) {
  std::uint64_t bytes = 0;
  std::error_code error;
  for (const auto& entry : fs::recursive_directory_iterator(dir, error)) {
    if (entry.is_regular_file()) bytes += entry.file_size();
  }
  return bytes;
}

class Client {
 public:
  explicit Client(server::VantageServer& server)
      : stub_(v1::ViewPlanner::NewStub(server.InProcessChannel())) {}
  std::string Create(const SessionConfig& config) {
    grpc::ClientContext context;
    v1::CreateSessionRequest request;
    wire::ToProto(config, request.mutable_config());
    v1::Session session;
    return stub_->CreateSession(&context, request, &session).ok() ? session.session_id() : "";
  }
  bool Integrate(v1::IntegrateScanRequest request, const std::string& id) {
    request.set_session_id(id);
    grpc::ClientContext context;
    v1::IntegrateScanResponse response;
    return stub_->IntegrateScan(&context, request, &response).ok();
  }
  std::string Export(const std::string& id) {
    grpc::ClientContext context;
    v1::ExportModelRequest request;
    request.set_session_id(id);
    request.set_format(v1::MODEL_FORMAT_OT);
    auto reader = stub_->ExportModel(&context, request);
    std::string data;
    v1::ModelChunk chunk;
    while (reader->Read(&chunk)) data += chunk.data();
    return reader->Finish().ok() ? data : "";
  }

 private:
  std::unique_ptr<v1::ViewPlanner::Stub> stub_;
};

server::ServerOptions Options(const std::string& dir, const std::string& fsync,
                              const std::string& codec, std::size_t compact_records) {
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.max_sessions = 256;
  options.state_dir = dir;
  options.fsync = fsync;
  options.journal_codec = codec;
  options.compact_records = compact_records;
  return options;
}

struct Latency {
  std::string name;
  double median_ms = 0, mean_ms = 0;
  double journal_bytes_per_scan = 0;
};

// Each IntegrateScan of `requests` in one session, timed one by one; no compaction on the way.
Latency MeasureLatency(const std::string& name, const std::string& fsync, const std::string& codec,
                       const SessionConfig& config,
                       const std::vector<v1::IntegrateScanRequest>& requests) {
  const std::string dir = fsync.empty() ? "" : FreshDir("latency");
  auto server =
      server::VantageServer::Start(Options(dir, dir.empty() ? "always" : fsync, codec, 1'000'000))
          .value();
  Client client(*server);
  const std::string id = client.Create(config);
  std::vector<double> times;
  for (const v1::IntegrateScanRequest& request : requests) {
    const Clock::time_point start = Clock::now();
    if (!client.Integrate(request, id)) return {name + " (failed)"};
    times.push_back(MillisecondsSince(start));
  }
  Latency latency{name};
  latency.mean_ms = std::accumulate(times.begin(), times.end(), 0.0) / double(times.size());
  std::sort(times.begin(), times.end());
  latency.median_ms = times[times.size() / 2];
  if (!dir.empty()) {
    latency.journal_bytes_per_scan =
        double(fs::file_size(dir + "/sessions/" + id + "/journal-0")) / double(requests.size());
    server.reset();
    fs::remove_all(dir);
  }
  return latency;
}

}  // namespace

int RunDurability(bool quick) {
  spdlog::set_level(spdlog::level::warn);
  const std::optional<sim::Mesh> mesh = BenchMesh(quick);
  if (!mesh) return 1;
  const sim::RangeSimulator simulator(*mesh);
  std::printf("state directory on %s\n", fs::temp_directory_path().c_str());

  // 1. IntegrateScan under each fsync policy and journal codec: 640x480 scans at 1 cm.
  const SessionConfig big = MakeConfig(0.01, 0.6, quick ? 160 : 640, quick ? 120 : 480);
  const std::vector<v1::IntegrateScanRequest> scans = Requests(simulator, big, quick ? 3 : 12);
  const double request_bytes =
      std::accumulate(scans.begin(), scans.end(), 0.0,
                      [](double sum, const auto& r) { return sum + double(r.ByteSizeLong()); }) /
      double(scans.size());
  std::printf("\n%zu scans of %dx%d at 1 cm, %.2f MB each as sent\n\n", scans.size(),
              big.sensor.width, big.sensor.height, request_bytes / 1e6);
  std::printf("| state | IntegrateScan median ms | mean ms | journal bytes per scan |\n");
  std::printf("|---|---:|---:|---:|\n");
  const std::vector<std::tuple<std::string, std::string, std::string>> policies = {
      {"memory only (no --state-dir)", "", "none"},     {"fsync never", "never", "none"},
      {"fsync interval", "interval", "none"},           {"fsync always", "always", "none"},
      {"fsync always, zstd journal", "always", "zstd"},
  };
  for (const auto& [name, fsync, codec] : policies) {
    const Latency latency = MeasureLatency(name, fsync, codec, big, scans);
    std::printf(
        "| %s | %.1f | %.1f | %s |\n", latency.name.c_str(), latency.median_ms, latency.mean_ms,
        fsync.empty() ? "-" : std::to_string(std::llround(latency.journal_bytes_per_scan)).c_str());
  }

  // 2. A compaction of that model: the .ot snapshot, the fresh journal and the record.
  {
    PlanningSession session = PlanningSession::Create(big).value();
    for (const v1::IntegrateScanRequest& request : scans) {
      Scan scan;
      (void)wire::FromProto(request, big.robot.sensor_mount, 1 << 24, &scan);
      (void)session.Integrate(scan).value();
    }
    server::StateOptions state;
    state.dir = FreshDir("compaction");
    auto store = server::StateStore::Open(state).value();
    server::state::SessionRecord record;
    record.set_session_id(std::string(32, 'a'));
    wire::ToProto(big, record.mutable_config());
    auto files = store->Create(record).value();
    std::uint64_t generation = 0;
    const double compact_ms = MedianMs(quick ? 1 : 5, [&] {
      (void)files->Compact(session.model(), session.navigation_map(), scans.size(), scans.size());
      ++generation;
    });
    const auto snapshot_bytes = fs::file_size(state.dir + "/sessions/" + record.session_id() +
                                              "/snapshot-" + std::to_string(generation) + ".ot");
    std::ostringstream saved;
    const double save_ms =
        MedianMs(quick ? 1 : 5, [&] { (void)session.model().Save(saved, ModelFormat::kFull); });
    std::printf(
        "\ncompaction of that model (%zu scans, %llu leaves): %.1f ms, a %.1f MB snapshot (its "
        "serialisation alone %.1f ms)\n",
        scans.size(), static_cast<unsigned long long>(session.model().Stats().tree_leaves),
        compact_ms, double(snapshot_bytes) / 1e6, save_ms);
    files.reset();
    store.reset();
    fs::remove_all(state.dir);
  }

  // 3. Recovery at start: 64 sessions of 20 scans each (the demo's 160x120 at 1 cm).
  const int sessions = quick ? 4 : 64, per_session = quick ? 3 : 20;
  const SessionConfig demo = MakeConfig(0.01, 0.6, 160, 120);
  const std::vector<v1::IntegrateScanRequest> demo_scans = Requests(simulator, demo, per_session);
  bool identical = true;
  std::printf("\n| recovery of %d sessions x %d scans (160x120, 1 cm) | state MB | start ms |\n",
              sessions, per_session);
  std::printf("|---|---:|---:|\n");
  for (const std::size_t compact : {std::size_t(64), std::size_t(quick ? 2 : 8)}) {
    const std::string dir = FreshDir("recovery");
    std::vector<std::string> ids;
    std::string first_model;
    {
      auto server = server::VantageServer::Start(Options(dir, "never", "none", compact)).value();
      Client client(*server);
      for (int s = 0; s < sessions; ++s) {
        ids.push_back(client.Create(demo));
        for (const v1::IntegrateScanRequest& request : demo_scans) {
          identical &= client.Integrate(request, ids.back());
        }
      }
      first_model = client.Export(ids[0]);
    }
    sync();  // the start reads what is on disk, not what a write left to do
    const Clock::time_point start = Clock::now();
    auto server = server::VantageServer::Start(Options(dir, "never", "none", compact)).value();
    const double start_ms = MillisecondsSince(start);
    identical &= Client(*server).Export(ids[0]) == first_model;
    const int in_journal = per_session % int(compact);
    const std::string layout =
        in_journal == per_session
            ? "every scan in the journal (--compact-records " + std::to_string(compact) + ")"
            : "a snapshot, " + std::to_string(in_journal) + " scans in the journal " +
                  "(--compact-records " + std::to_string(compact) + ")";
    std::printf("| %s | %.1f | %.0f |\n", layout.c_str(), double(FolderBytes(dir)) / 1e6, start_ms);
    server.reset();
    fs::remove_all(dir);
  }
  std::printf("\nrestored models leaf-for-leaf equal: %s\n", identical ? "yes" : "no");
  return identical ? 0 : 1;
}

}  // namespace vantage::bench
