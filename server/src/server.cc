#include "server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <algorithm>

namespace vantage::server {

StatusOr<std::unique_ptr<VantageServer>> VantageServer::Start(const ServerOptions& options) {
  VANTAGE_RETURN_IF_ERROR(ValidateServerOptions(options));
  std::unique_ptr<VantageServer> server(new VantageServer());
  const std::size_t threads = options.threads > 0
                                  ? std::size_t(options.threads)
                                  : std::max<std::size_t>(1, std::thread::hardware_concurrency());
  const auto ttl_ms = static_cast<std::int64_t>(options.session_ttl_s * 1000.0);
  server->sessions_ = std::make_unique<SessionStore>(options.max_sessions, ttl_ms);
  // The evaluation pool's callers take part in their own loops, so threads - 1 helpers suffice.
  server->pool_ = std::make_unique<ThreadPool>(std::max<std::size_t>(1, threads - 1));
  server->work_ = std::make_unique<WorkQueue>(threads);
  ServiceLimits limits;
  limits.default_engine = options.engine;
  limits.max_points = options.max_points;
  server->service_ =
      std::make_unique<PlannerService>(*server->sessions_, *server->work_, *server->pool_, limits);

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen, grpc::InsecureServerCredentials(), &server->port_);
  builder.RegisterService(server->service_.get());
  const int max_bytes = options.max_message_mb * 1024 * 1024;
  builder.SetMaxReceiveMessageSize(max_bytes);
  builder.SetMaxSendMessageSize(max_bytes);
  server->server_ = builder.BuildAndStart();
  if (!server->server_ || server->port_ == 0) {
    return Status::InvalidArgument("cannot listen on " + options.listen);
  }
  server->server_->GetHealthCheckService()->SetServingStatus(true);
  if (ttl_ms > 0) {
    const auto period = std::chrono::milliseconds(std::clamp<std::int64_t>(ttl_ms / 4, 10, 1000));
    server->janitor_ = std::thread([raw = server.get(), period] { raw->JanitorLoop(period); });
  }
  return server;
}

VantageServer::~VantageServer() { Shutdown(std::chrono::milliseconds(0)); }

std::shared_ptr<grpc::Channel> VantageServer::InProcessChannel() {
  grpc::ChannelArguments arguments;
  arguments.SetMaxReceiveMessageSize(-1);
  arguments.SetMaxSendMessageSize(-1);
  return server_->InProcessChannel(arguments);
}

void VantageServer::JanitorLoop(std::chrono::milliseconds period) {
  std::unique_lock<std::mutex> lock(janitor_mutex_);
  while (!janitor_wake_.wait_for(lock, period, [this] { return stopping_; })) {
    for (const std::string& id : sessions_->EvictIdle()) {
      spdlog::info("evicted idle session {}", id);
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
