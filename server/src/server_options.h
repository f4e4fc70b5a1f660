// vantage-server's options: flags, or a YAML file with the same keys.
#pragma once

#include <cstddef>
#include <string>

#include "vantage/status.h"
#include "vantage/visibility.h"

namespace vantage::server {

struct ServerOptions {
  std::string listen = "127.0.0.1:50051";  // HOST:PORT; port 0 picks a free one
  std::size_t max_sessions = 64;
  double session_ttl_s = 3600;  // idle sessions are evicted after this; 0 never
  int max_message_mb = 64;      // largest request or response
  int threads = 0;              // worker threads; 0: one per core
  std::string log_level = "info";
  double grace_period_s = 5;              // on SIGTERM/SIGINT, in-flight calls get this long
  std::size_t max_points = 5'000'000;     // per scan
  EngineKind engine = EngineKind::kFast;  // for requests that leave it unspecified
};

Status ValidateServerOptions(const ServerOptions& options);

// Reads a YAML mapping whose keys are the flag names (listen, max-sessions, session-ttl,
// max-message-mb, threads, log-level, grace-period, max-points, engine; '_' may stand for '-')
// over `options`. Unknown keys and bad values are invalid_argument naming the key.
Status LoadServerOptionsYaml(const std::string& path, ServerOptions* options);

}  // namespace vantage::server
