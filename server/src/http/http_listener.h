// The server's HTTP side (cpp-httplib from Debian): GET /metrics in the Prometheus text format,
// over TLS when the gRPC side has it, and with an auth file only for an admin tenant's bearer
// token (the metrics name every tenant). It runs on its own thread and never touches a session
// lock: a scrape reads counters and the session store's list.
#pragma once

#include <functional>
#include <future>
#include <memory>
#include <string>

#include "security/auth.h"
#include "vantage/status.h"

namespace httplib {
class Server;
}

namespace vantage::server {

struct HttpListenerOptions {
  std::string listen;  // HOST:PORT; port 0 picks one
  std::string tls_cert, tls_key, tls_client_ca;
  const Authenticator* auth = nullptr;  // null: no auth file, no token asked
};

class HttpListener {
 public:
  using Render = std::function<std::string()>;
  // `add_routes` adds what the listener serves besides /metrics (the viewer).
  static StatusOr<std::unique_ptr<HttpListener>> Start(
      const HttpListenerOptions& options, Render metrics,
      const std::function<void(httplib::Server*)>& add_routes = {});
  ~HttpListener();

  int port() const { return port_; }
  const std::string& host() const { return host_; }

 private:
  HttpListener() = default;

  std::unique_ptr<httplib::Server> server_;
  std::future<void> serving_;  // the listening thread
  std::string host_;
  int port_ = 0;
};

}  // namespace vantage::server
