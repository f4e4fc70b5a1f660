// The server's transport: plaintext, TLS, or TLS that requires verified client certificates.
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>

#include "server_options.h"
#include "vantage/status.h"

namespace vantage::server {

// The credentials of `options` (tls-cert, tls-key, tls-client-ca; plaintext when they are
// empty). A file that is missing, unreadable or not PEM is invalid_argument naming the option.
StatusOr<std::shared_ptr<grpc::ServerCredentials>> ServerCredentialsFor(
    const ServerOptions& options);

// Server reflection on or off for one server: linking gRPC's reflection library puts its plugin
// on every server of the process, and a server with an auth file must not describe itself to
// anyone.
class ReflectionOption final : public grpc::ServerBuilderOption {
 public:
  explicit ReflectionOption(bool enabled) : enabled_(enabled) {}
  void UpdateArguments(grpc::ChannelArguments*) override {}
  void UpdatePlugins(std::vector<std::unique_ptr<grpc::ServerBuilderPlugin>>* plugins) override;

 private:
  bool enabled_;
};

}  // namespace vantage::server
