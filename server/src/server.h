// A running Vantage server: the gRPC server (plaintext or TLS) with health checking and (without
// an auth file) reflection, the session store with its idle-session janitor, and the worker
// threads.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "http/http_listener.h"
#include "metrics/server_metrics.h"
#include "planner_service.h"
#include "server_options.h"
#include "session_store.h"
#include "work_queue.h"

namespace vantage::server {

class VantageServer {
 public:
  // Binds and starts serving; health is SERVING once this returns.
  static StatusOr<std::unique_ptr<VantageServer>> Start(const ServerOptions& options);
  ~VantageServer();

  // The bound port (the chosen one when the options asked for port 0).
  int port() const { return port_; }
  std::shared_ptr<grpc::Channel> InProcessChannel();
  SessionStore& sessions() { return *sessions_; }
  const ServerMetrics& metrics() const { return *metrics_; }
  // The metrics' HTTP listener (none without metrics_listen).
  const HttpListener* metrics_listener() const { return metrics_listener_.get(); }

  // Health NOT_SERVING, then waits up to `grace` for in-flight calls before cancelling them.
  void Shutdown(std::chrono::milliseconds grace);

 private:
  VantageServer() = default;
  void JanitorLoop(std::chrono::milliseconds period);

  // Brings back the sessions of the state directory.
  Status RestoreSessions();

  std::unique_ptr<ServerMetrics> metrics_ = std::make_unique<ServerMetrics>();
  std::unique_ptr<Authenticator> auth_;  // null without an auth file
  std::unique_ptr<StateStore> state_;
  std::unique_ptr<SessionStore> sessions_;
  std::unique_ptr<ThreadPool> pool_;
  std::unique_ptr<WorkQueue> work_;
  std::unique_ptr<PlannerService> service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  std::unique_ptr<HttpListener> metrics_listener_;

  std::mutex janitor_mutex_;
  std::condition_variable janitor_wake_;
  bool stopping_ = false;
  std::thread janitor_;
};

}  // namespace vantage::server
