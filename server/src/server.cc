#include "server.h"

#include <grpcpp/health_check_service_interface.h>
#include <malloc.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <sstream>

#include "http/viewer_api.h"
#include "security/tls.h"
#include "vantage/wire/conversions.h"

namespace vantage::server {
namespace {

// The viewer's files: the option's folder, else beside the binary (the build tree's
// server/viewer) or where it is installed (../share/vantage/viewer); empty when none has them.
std::string ViewerFilesDir(const std::string& option) {
  if (!option.empty()) return option;
  std::error_code error;
  const std::filesystem::path binary = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return "";
  for (const std::filesystem::path& dir :
       {binary.parent_path() / "viewer", binary.parent_path() / "../share/vantage/viewer"}) {
    if (std::filesystem::exists(dir / "index.html", error)) return dir.lexically_normal().string();
  }
  return "";
}

}  // namespace

StatusOr<std::unique_ptr<VantageServer>> VantageServer::Start(const ServerOptions& options) {
  VANTAGE_RETURN_IF_ERROR(ValidateServerOptions(options));
  std::unique_ptr<VantageServer> server(new VantageServer());
  const std::size_t threads = options.threads > 0
                                  ? std::size_t(options.threads)
                                  : std::max<std::size_t>(1, std::thread::hardware_concurrency());
  const auto ttl_ms = static_cast<std::int64_t>(options.session_ttl_s * 1000.0);
  StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials = ServerCredentialsFor(options);
  if (!credentials.ok()) return credentials.status();
  if (!options.auth_file.empty()) {
    StatusOr<Authenticator> auth = Authenticator::Load(options.auth_file);
    if (!auth.ok()) return auth.status();
    spdlog::info("auth-file {}: {} tenants; every call needs a bearer token", options.auth_file,
                 auth->size());
    server->auth_ = std::make_unique<Authenticator>(std::move(*auth));
  }
  if (!options.state_dir.empty()) {
    StateOptions state;
    state.dir = options.state_dir;
    state.fsync = FsyncPolicyFromName(options.fsync).value();
    state.codec = options.journal_codec == "zstd" ? JournalCodec::kZstd : JournalCodec::kRaw;
    state.compact_records = options.compact_records;
    state.compact_bytes = std::uint64_t(options.compact_mb) << 20;
    state.keep_evicted = options.keep_evicted;
    state.metrics = &server->metrics_->state;
    StatusOr<std::unique_ptr<StateStore>> store = StateStore::Open(state);
    if (!store.ok()) return store.status();
    server->state_ = std::move(*store);
  }
  MemoryBudget budget;
  budget.server = std::uint64_t(options.max_memory_mb) << 20;
  if (budget.server == 0) {
    budget.server =
        std::uint64_t(sysconf(_SC_PHYS_PAGES)) * std::uint64_t(sysconf(_SC_PAGE_SIZE)) / 4 * 3;
  }
  budget.session = std::uint64_t(options.max_session_mb) << 20;
  server->sessions_ = std::make_unique<SessionStore>(
      options.max_sessions, ttl_ms, SessionStore::SystemNowMs, server->state_.get(), budget);
  // The evaluation pool's callers take part in their own loops, so threads - 1 helpers suffice.
  server->pool_ = std::make_unique<ThreadPool>(std::max<std::size_t>(1, threads - 1));
  server->work_ = std::make_unique<WorkQueue>(threads);
  ServiceLimits limits;
  limits.default_engine = options.engine;
  limits.max_points = options.max_points;
  // Answers fit the message cap: export chunks leave room for their framing.
  limits.max_message_bytes = std::size_t(options.max_message_mb) << 20;
  limits.max_ray_m = options.max_ray_m;
  limits.max_plan_rays = options.max_plan_rays;
  limits.export_chunk_bytes = std::min<std::size_t>(1 << 20, limits.max_message_bytes - 4096);
  server->service_ =
      std::make_unique<PlannerService>(*server->sessions_, *server->work_, *server->pool_, limits,
                                       server->auth_.get(), server->metrics_.get());
  if (server->state_) VANTAGE_RETURN_IF_ERROR(server->RestoreSessions());

  grpc::EnableDefaultHealthCheckService(true);
  grpc::ServerBuilder builder;
  // Reflection would describe the API to anyone: with an auth file it is off.
  builder.SetOption(std::make_unique<ReflectionOption>(server->auth_ == nullptr));
  builder.AddListeningPort(options.listen, *credentials, &server->port_);
  builder.RegisterService(server->service_.get());
  const int max_bytes = options.max_message_mb * 1024 * 1024;
  builder.SetMaxReceiveMessageSize(max_bytes);
  builder.SetMaxSendMessageSize(max_bytes);
  server->server_ = builder.BuildAndStart();
  if (!server->server_ || server->port_ == 0) {
    return Status::InvalidArgument(
        "cannot listen on " + options.listen +
        (options.tls_cert.empty() ? std::string()
                                  : " (with TLS: are tls-cert and tls-key a certificate and its "
                                    "key?)"));
  }
  if (!options.metrics_listen.empty()) {
    HttpListenerOptions http;
    http.listen = options.metrics_listen;
    http.tls_cert = options.tls_cert, http.tls_key = options.tls_key;
    http.tls_client_ca = options.tls_client_ca;
    http.auth = server->auth_.get();
    ViewerOptions viewer;
    viewer.files_dir = ViewerFilesDir(options.viewer_dir);
    viewer.auth = server->auth_.get();
    viewer.remote_without_auth = options.viewer_remote;
    StatusOr<std::unique_ptr<HttpListener>> listener = HttpListener::Start(
        http,
        [raw = server.get()] { return raw->metrics_->Render(*raw->sessions_, raw->auth_.get()); },
        [raw = server.get(), viewer](httplib::Server* routes) {
          AddViewerRoutes(routes, raw->sessions_.get(), viewer);
        });
    if (!listener.ok()) return listener.status();
    server->metrics_listener_ = std::move(*listener);
  }
  server->server_->GetHealthCheckService()->SetServingStatus(true);
  if (server->auth_ == nullptr) {
    // Named by the port it chose (a listen address may give port 0).
    const std::string address =
        options.listen.substr(0, options.listen.rfind(':')) + ":" + std::to_string(server->port_);
    const bool loopback = options.listen.rfind("127.", 0) == 0 ||
                          options.listen.rfind("localhost:", 0) == 0 ||
                          options.listen.rfind("[::1]:", 0) == 0;
    const std::string warning =
        "no auth-file: every client that reaches {} may read, change and delete every session";
    if (loopback) {
      spdlog::info(fmt::runtime(warning), address);
    } else {
      spdlog::warn(fmt::runtime(warning), address);
    }
  }
  {
    const auto period = std::chrono::milliseconds(
        ttl_ms > 0 ? std::clamp<std::int64_t>(ttl_ms / 4, 10, 1000) : 1000);
    server->janitor_ = std::thread([raw = server.get(), period] { raw->JanitorLoop(period); });
  }
  return server;
}

VantageServer::~VantageServer() { Shutdown(std::chrono::milliseconds(0)); }

Status VantageServer::RestoreSessions() {
  const auto start = std::chrono::steady_clock::now();
  std::size_t restored = 0, scans = 0;
  for (FoundSession& found : state_->Recover()) {
    const state::SessionRecord record = found.files->record();
    const auto fail = [&](const std::string& why) { state_->Quarantine(found.files->dir(), why); };
    SessionConfig config;
    if (Status valid = wire::FromProto(record.config(), &config); !valid.ok()) {
      fail("its configuration is invalid: " + valid.message());
      continue;
    }
    StatusOr<PartialModel> model = Status::Internal("");
    if (found.snapshot.empty()) {
      model = PartialModel::Create(config.model);
    } else {
      model =
          PartialModel::Load(std::string_view(found.snapshot), ModelFormat::kFull, config.model);
    }
    if (!model.ok()) {
      fail("its snapshot does not load: " + model.status().message());
      continue;
    }
    model->set_scans_integrated(record.snapshot_scans());
    std::optional<PartialModel> navigation;
    if (!found.navigation_snapshot.empty() && config.navigation.enabled) {
      StatusOr<PartialModel> map = PartialModel::Load(
          std::string_view(found.navigation_snapshot), ModelFormat::kFull,
          NavigationModelConfig(config.navigation, config.model, MovementLimits(config.robot)));
      if (!map.ok()) {
        fail("its navigation snapshot does not load: " + map.status().message());
        continue;
      }
      map->set_scans_integrated(record.snapshot_scans());
      navigation = std::move(*map);
    }
    const std::map<std::string, double> first_best(record.first_best_scores().begin(),
                                                   record.first_best_scores().end());
    StatusOr<PlanningSession> planning =
        PlanningSession::Restore(config, std::move(*model), first_best, std::move(navigation));
    if (!planning.ok()) {
      fail(planning.status().message());
      continue;
    }
    // The journal's scans, replayed as they were integrated.
    std::uint64_t sequence = record.snapshot_sequence();
    Status replayed = Status::Ok();
    IntegrationOptions options;
    options.pool = pool_.get();
    for (const std::string& bytes : found.records) {
      v1::IntegrateScanRequest request;
      Scan scan;
      if (!request.ParseFromString(bytes)) {
        replayed = Status::InvalidArgument("a journal record is not an IntegrateScanRequest");
        break;
      }
      replayed = wire::FromProto(request, config.robot.sensor_mount,
                                 std::numeric_limits<std::size_t>::max(), &scan);
      if (replayed.ok()) replayed = planning->Integrate(scan, options).status();
      if (!replayed.ok()) break;
      sequence = std::max<std::uint64_t>(sequence, request.sequence());
      ++scans;
    }
    if (!replayed.ok()) {
      fail("its journal does not replay: " + replayed.message());
      continue;
    }
    sessions_->Adopt(std::make_shared<Session>(record.session_id(), std::move(*planning),
                                               record.created_unix_ms(), std::move(found.files),
                                               sequence, record.tenant()));
    ++restored;
    metrics_->sessions_recovered.Add();
  }
  spdlog::info(
      "state directory {}: {} sessions restored ({} journaled scans replayed) in {:.0f} ms",
      state_->options().dir, restored, scans,
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  return Status::Ok();
}

std::shared_ptr<grpc::Channel> VantageServer::InProcessChannel() {
  grpc::ChannelArguments arguments;
  arguments.SetMaxReceiveMessageSize(-1);
  arguments.SetMaxSendMessageSize(-1);
  return server_->InProcessChannel(arguments);
}

void VantageServer::JanitorLoop(std::chrono::milliseconds period) {
  std::unique_lock<std::mutex> lock(janitor_mutex_);
  int idle_ticks = 3;  // ticks since the last session ended (3 or more: nothing to give back)
  while (!janitor_wake_.wait_for(lock, period, [this] { return stopping_; })) {
    for (const std::string& id : sessions_->EvictIdle()) {
      spdlog::info("evicted idle session {}", id);
      metrics_->evictions.Add();
    }
    // Once idle, what the last calls and connections freed goes back to the system too.
    if (sessions_->size() > 0) {
      idle_ticks = 0;
    } else if (idle_ticks < 3) {
      ++idle_ticks;
      service_->ReleaseScratch();
      malloc_trim(0);
    }
  }
}

void VantageServer::Shutdown(std::chrono::milliseconds grace) {
  {
    std::lock_guard<std::mutex> lock(janitor_mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  janitor_wake_.notify_all();
  if (janitor_.joinable()) janitor_.join();
  if (server_) {
    server_->GetHealthCheckService()->SetServingStatus(false);
    server_->Shutdown(std::chrono::system_clock::now() + grace);
  }
  work_.reset();  // finishes what is queued (their calls are cancelled by now)
  if (server_) server_->Wait();
}

}  // namespace vantage::server
