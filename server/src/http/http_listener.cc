#include "http/http_listener.h"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <chrono>

namespace vantage::server {
namespace {

// The caller's tenant when the request may see the metrics; otherwise the answer is set (401
// without a good token, 403 for a tenant that is not an admin) and nothing is returned.
bool MaySeeMetrics(const Authenticator* auth, const httplib::Request& request,
                   httplib::Response* response) {
  if (auth == nullptr) return true;
  StatusOr<Tenant> tenant = auth->Authenticate(request.get_header_value("Authorization"));
  if (!tenant.ok()) {
    response->status = 401;
    response->set_header("WWW-Authenticate", "Bearer");
    response->set_content(tenant.status().message() + "\n", "text/plain");
    return false;
  }
  if (!tenant->admin) {
    response->status = 403;
    response->set_content(
        "the metrics name every tenant: tenant " + tenant->name + " is not an admin\n",
        "text/plain");
    return false;
  }
  return true;
}

}  // namespace

StatusOr<std::unique_ptr<HttpListener>> HttpListener::Start(
    const HttpListenerOptions& options, Render metrics,
    const std::function<void(httplib::Server*)>& add_routes) {
  const std::size_t colon = options.listen.rfind(':');
  if (colon == std::string::npos) {
    return Status::InvalidArgument("metrics-listen must be HOST:PORT, got '" + options.listen +
                                   "'");
  }
  std::unique_ptr<HttpListener> listener(new HttpListener());
  listener->host_ = options.listen.substr(0, colon);
  if (listener->host_.size() > 2 && listener->host_.front() == '[') {
    listener->host_ = listener->host_.substr(1, listener->host_.size() - 2);  // [::1]
  }
  const int port = std::stoi(options.listen.substr(colon + 1));
  if (options.tls_cert.empty()) {
    listener->server_ = std::make_unique<httplib::Server>();
  } else {
    listener->server_ = std::make_unique<httplib::SSLServer>(
        options.tls_cert.c_str(), options.tls_key.c_str(),
        options.tls_client_ca.empty() ? nullptr : options.tls_client_ca.c_str());
  }
  if (!listener->server_->is_valid()) {
    return Status::InvalidArgument(
        "metrics-listen: the HTTP server could not be set up (with "
        "TLS: are tls-cert and tls-key a certificate and its key?)");
  }
  const Authenticator* auth = options.auth;
  listener->server_->Get(
      "/metrics", [auth, metrics](const httplib::Request& request, httplib::Response& response) {
        if (!MaySeeMetrics(auth, request, &response)) return;
        response.set_content(metrics(), "text/plain; version=0.0.4; charset=utf-8");
      });
  if (add_routes) add_routes(listener->server_.get());
  listener->port_ = port == 0
                        ? listener->server_->bind_to_any_port(listener->host_)
                        : (listener->server_->bind_to_port(listener->host_, port) ? port : -1);
  if (listener->port_ <= 0) {
    return Status::InvalidArgument("metrics-listen: cannot listen on " + options.listen);
  }
  listener->serving_ = std::async(std::launch::async, [server = listener->server_.get()] {
    if (!server->listen_after_bind()) spdlog::error("metrics listener stopped with an error");
  });
  return listener;
}

HttpListener::~HttpListener() {
  if (!serving_.valid()) return;
  // A stop before the thread began to listen would be lost: stop until it has ended.
  do {
    server_->stop();
  } while (serving_.wait_for(std::chrono::milliseconds(10)) != std::future_status::ready);
}

}  // namespace vantage::server
