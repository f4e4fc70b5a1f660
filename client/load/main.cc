// vantage-load: N clients on their own sessions and M clients sharing one, each sending
// IntegrateScan and PlanViews in a loop for T seconds against a running vantage-server. Prints the
// latency percentiles per RPC, errors by status code, plans per second, and (with --server-pid)
// the server's memory at start, at its peak and after every session is deleted.
#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "vantage/sim/objects.h"
#include "vantage/sim/range_simulator.h"
#include "vantage/v1/planner.grpc.pb.h"
#include "vantage/wire/conversions.h"
#include "vantage/wire/credentials.h"
#include "vantage/wire/session_id.h"

namespace {

using namespace vantage;
using Clock = std::chrono::steady_clock;
namespace v1 = ::vantage::v1;

struct LoadOptions {
  std::string server;
  int clients = 16;  // each on its own session
  int shared = 0;    // these share one session
  double seconds = 30;
  std::string sensor = "64x48";
  double resolution = 0.02;
  int candidates = 16;
  wire::TlsFiles tls;
  std::string token_file;
  int server_pid = 0;
  bool require_no_errors = false;
  double max_memory_growth = -1;  // after the deletes against the start; < 0: not checked
};

// Resident memory of a process, from /proc; 0 if it cannot be read.
double ResidentMb(int pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0;
}

struct Record {
  std::map<std::string, std::vector<double>> ms;  // per RPC
  std::map<std::string, int> errors;              // "RPC CODE: message" counts
};

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t at = std::min(values.size() - 1, std::size_t(p * double(values.size())));
  return values[at];
}

class Client {
 public:
  Client(const LoadOptions& options, std::shared_ptr<grpc::ChannelCredentials> credentials,
         std::string token)
      : stub_(v1::ViewPlanner::NewStub(grpc::CreateChannel(options.server, credentials))),
        token_(std::move(token)) {}

  void Tag(grpc::ClientContext* context, const std::string& session_id) const {
    context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    if (!session_id.empty()) context->AddMetadata(wire::kSessionIdMetadata, session_id);
    if (!token_.empty()) context->AddMetadata(wire::kAuthorizationKey, wire::BearerValue(token_));
  }
  grpc::Status Create(const v1::SessionConfig& config, std::string* id) {
    v1::CreateSessionRequest request;
    *request.mutable_config() = config;
    request.set_session_id(wire::NewSessionId());
    grpc::ClientContext context;
    Tag(&context, request.session_id());
    v1::Session session;
    const grpc::Status status = stub_->CreateSession(&context, request, &session);
    *id = session.session_id();
    return status;
  }
  grpc::Status Delete(const std::string& id) {
    v1::DeleteSessionRequest request;
    request.set_session_id(id);
    grpc::ClientContext context;
    Tag(&context, id);
    v1::DeleteSessionResponse response;
    return stub_->DeleteSession(&context, request, &response);
  }
  v1::ViewPlanner::Stub& stub() { return *stub_; }

 private:
  std::unique_ptr<v1::ViewPlanner::Stub> stub_;
  std::string token_;
};

// One client's loop on `session_id` until `end`.
void Drive(Client& client, const std::string& session_id, bool numbered, int seed,
           const std::vector<v1::IntegrateScanRequest>& scans, int candidates,
           Clock::time_point end, Record* record) {
  std::uint64_t sequence = 0;
  for (std::size_t i = std::size_t(seed); Clock::now() < end; ++i) {
    const auto timed = [&](const char* rpc, auto&& call) {
      const Clock::time_point start = Clock::now();
      const grpc::Status status = call();
      record->ms[rpc].push_back(
          std::chrono::duration<double, std::milli>(Clock::now() - start).count());
      if (!status.ok()) {
        ++record->errors[std::string(rpc) + " " + std::to_string(status.error_code()) + ": " +
                         status.error_message().substr(0, 120)];
      }
    };
    v1::IntegrateScanRequest scan = scans[i % scans.size()];
    scan.set_session_id(session_id);
    if (numbered) scan.set_sequence(++sequence);
    timed("IntegrateScan", [&] {
      grpc::ClientContext context;
      client.Tag(&context, session_id);
      v1::IntegrateScanResponse response;
      return client.stub().IntegrateScan(&context, scan, &response);
    });
    timed("PlanViews", [&] {
      v1::PlanViewsRequest plan;
      plan.set_session_id(session_id);
      (*plan.mutable_synthesis()->mutable_params())["count"] = std::to_string(candidates);
      plan.set_top_k(4);
      grpc::ClientContext context;
      client.Tag(&context, session_id);
      v1::PlanViewsResponse response;
      return client.stub().PlanViews(&context, plan, &response);
    });
  }
}

struct Phase {
  Record record;
  double seconds = 0;
};

// Every client's session made, driven for `seconds`, deleted, and the clients gone (their
// connections closed, as when the robots leave); then a pause in which the server gives memory
// back.
Phase RunPhase(const LoadOptions& options,
               const std::shared_ptr<grpc::ChannelCredentials>& credentials,
               const std::string& token, const v1::SessionConfig& config,
               const std::vector<v1::IntegrateScanRequest>& scans, double seconds) {
  const int total = options.clients + options.shared;
  std::vector<std::unique_ptr<Client>> clients;
  for (int i = 0; i < total; ++i) {
    clients.push_back(std::make_unique<Client>(options, credentials, token));
  }
  std::vector<std::string> sessions(std::size_t(options.clients));
  std::string shared_session;
  Phase phase;
  Record& setup = phase.record;
  for (int i = 0; i < options.clients; ++i) {
    const grpc::Status status = clients[std::size_t(i)]->Create(config, &sessions[std::size_t(i)]);
    if (!status.ok()) ++setup.errors["CreateSession " + status.error_message().substr(0, 120)];
  }
  if (options.shared > 0) {
    const grpc::Status status = clients.back()->Create(config, &shared_session);
    if (!status.ok()) ++setup.errors["CreateSession " + status.error_message().substr(0, 120)];
  }
  const Clock::time_point begin = Clock::now();
  const Clock::time_point end = begin + std::chrono::milliseconds(std::int64_t(seconds * 1000));
  std::vector<Record> records(static_cast<std::size_t>(total));
  std::vector<std::thread> threads;
  for (int i = 0; i < total; ++i) {
    const bool own = i < options.clients;
    threads.emplace_back([&, i, own] {
      Drive(*clients[std::size_t(i)], own ? sessions[std::size_t(i)] : shared_session, own, i,
            scans, options.candidates, end, &records[std::size_t(i)]);
    });
  }
  for (std::thread& thread : threads) thread.join();
  phase.seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  for (int i = 0; i < options.clients; ++i) {
    const grpc::Status status = clients[std::size_t(i)]->Delete(sessions[std::size_t(i)]);
    if (!status.ok()) ++setup.errors["DeleteSession " + status.error_message().substr(0, 120)];
  }
  if (options.shared > 0) {
    const grpc::Status status = clients.back()->Delete(shared_session);
    if (!status.ok()) ++setup.errors["DeleteSession " + status.error_message().substr(0, 120)];
  }
  clients.clear();
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the server gives memory back when idle
  for (const Record& record : records) {
    for (const auto& [rpc, ms] : record.ms) {
      setup.ms[rpc].insert(setup.ms[rpc].end(), ms.begin(), ms.end());
    }
    for (const auto& [what, count] : record.errors) setup.errors[what] += count;
  }
  return phase;
}

int Run(const LoadOptions& options) {
  StatusOr<std::shared_ptr<grpc::ChannelCredentials>> credentials =
      wire::ChannelCredentialsFor(options.tls);
  if (!credentials.ok()) {
    std::cerr << "vantage-load: " << credentials.status().message() << "\n";
    return 2;
  }
  std::string token;
  if (!options.token_file.empty()) {
    std::ifstream file(options.token_file);
    if (!std::getline(file, token) || token.empty()) {
      std::cerr << "vantage-load: --token-file " << options.token_file << ": no token\n";
      return 2;
    }
  }
  int width = 0, height = 0;
  if (std::sscanf(options.sensor.c_str(), "%dx%d", &width, &height) != 2) {
    std::cerr << "vantage-load: --sensor must be WxH, got '" << options.sensor << "'\n";
    return 2;
  }
  v1::SessionConfig config;
  config.mutable_model()->set_resolution(options.resolution);
  config.mutable_sensor()->set_width(width);
  config.mutable_sensor()->set_height(height);
  // Scans of a sphere from eyes around it, made once.
  StatusOr<sim::Mesh> mesh = sim::LoadObject("sphere", 0.3);
  if (!mesh.ok()) {
    std::cerr << "vantage-load: " << mesh.status().message() << "\n";
    return 2;
  }
  const sim::RangeSimulator simulator(*mesh);
  const Sensor sensor(SensorConfig{width, height, 58, 45, 0.1, 3.0});
  std::vector<v1::IntegrateScanRequest> scans;
  for (int i = 0; i < 8; ++i) {
    const double angle = 2.0 * M_PI * i / 8;
    const Pose pose =
        LookAt(Vec3(std::cos(angle), std::sin(angle), 0.4 * std::sin(2 * angle)), Vec3::Zero());
    const sim::SimulatedScan simulated = simulator.Scan(sensor, pose);
    Scan scan;
    scan.sensor_pose = pose;
    scan.points = simulated.points;
    scan.misses = simulated.no_returns;
    scans.emplace_back();
    wire::ToProto(scan, &scans.back());
  }

  // A warm-up first (as many clients, a few seconds, then every session deleted): the server's
  // threads, connections and code are then as a serving server has them, and the start is
  // measured from there.
  if (options.server_pid > 0) {
    (void)RunPhase(options, *credentials, token, config, scans, std::min(3.0, options.seconds));
  }
  const double start_mb = options.server_pid > 0 ? ResidentMb(options.server_pid) : 0;
  std::atomic<bool> running{true};
  double peak_mb = start_mb;
  std::thread monitor([&] {
    while (running) {
      if (options.server_pid > 0) peak_mb = std::max(peak_mb, ResidentMb(options.server_pid));
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  const Phase phase = RunPhase(options, *credentials, token, config, scans, options.seconds);
  running = false;
  monitor.join();
  const double after_mb = options.server_pid > 0 ? ResidentMb(options.server_pid) : 0;
  Record all = phase.record;
  const double elapsed_s = phase.seconds;
  std::printf(
      "vantage-load: %d clients on their own sessions, %d sharing one, %.1f s, sensor %s, "
      "%g cm, %d candidates\n\n",
      options.clients, options.shared, elapsed_s, options.sensor.c_str(), options.resolution * 100,
      options.candidates);
  std::printf(
      "| rpc | calls | p50 ms | p95 ms | p99 ms | max ms |\n|---|---:|---:|---:|---:|---:|\n");
  for (const auto& [rpc, ms] : all.ms) {
    std::printf("| %s | %zu | %.1f | %.1f | %.1f | %.1f |\n", rpc.c_str(), ms.size(),
                Percentile(ms, 0.5), Percentile(ms, 0.95), Percentile(ms, 0.99),
                Percentile(ms, 1.0));
  }
  int errors = 0;
  for (const auto& [what, count] : all.errors) errors += count;
  std::printf("\nplans per second: %.1f\nerrors: %d\n",
              double(all.ms["PlanViews"].size()) / elapsed_s, errors);
  for (const auto& [what, count] : all.errors) std::printf("  %d x %s\n", count, what.c_str());
  if (options.server_pid > 0) {
    std::printf(
        "server memory: start %.1f MB, peak %.1f MB, after every session was deleted "
        "%.1f MB\n",
        start_mb, peak_mb, after_mb);
  }
  bool ok = true;
  if (options.require_no_errors && errors > 0) ok = false;
  if (options.max_memory_growth >= 0 && options.server_pid > 0 &&
      after_mb > start_mb * (1.0 + options.max_memory_growth)) {
    std::printf("vantage-load: the memory did not come back within %.0f %% of the start\n",
                100 * options.max_memory_growth);
    ok = false;
  }
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  LoadOptions options;
  CLI::App app{"vantage-load: clients in a loop against a vantage-server"};
  app.add_option("--server", options.server, "HOST:PORT")->required();
  app.add_option("--clients", options.clients, "clients, each on its own session")
      ->capture_default_str();
  app.add_option("--shared", options.shared, "clients more, all on one session")
      ->capture_default_str();
  app.add_option("--seconds", options.seconds, "how long")->capture_default_str();
  app.add_option("--sensor", options.sensor, "WxH of the sessions' sensor")->capture_default_str();
  app.add_option("--resolution", options.resolution, "voxel size")->capture_default_str();
  app.add_option("--candidates", options.candidates, "view-sphere candidates a plan")
      ->capture_default_str();
  app.add_option("--tls-ca", options.tls.ca, "TLS: the CA of the server's certificate");
  app.add_option("--tls-cert", options.tls.cert, "mTLS: the client certificate");
  app.add_option("--tls-key", options.tls.key, "mTLS: its key");
  app.add_option("--token-file", options.token_file, "a file whose first line is the token");
  app.add_option("--server-pid", options.server_pid,
                 "the server's process (on this machine), for its memory");
  app.add_flag("--require-no-errors", options.require_no_errors, "exit 1 if any call failed");
  app.add_option("--max-memory-growth", options.max_memory_growth,
                 "exit 1 if the memory after the deletes passes the start by this fraction");
  CLI11_PARSE(app, argc, argv);
  if (options.clients < 0 || options.shared < 0 || options.clients + options.shared < 1 ||
      !(options.seconds > 0)) {
    std::cerr << "vantage-load: give at least one client and seconds > 0\n";
    return 2;
  }
  return Run(options);
}
