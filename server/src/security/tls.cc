#include "security/tls.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>

#include "vantage/wire/credentials.h"

namespace vantage::server {

StatusOr<std::shared_ptr<grpc::ServerCredentials>> ServerCredentialsFor(
    const ServerOptions& options) {
  if (options.tls_cert.empty()) return grpc::InsecureServerCredentials();
  StatusOr<std::string> cert = wire::ReadPem(options.tls_cert, "tls-cert", "CERTIFICATE");
  if (!cert.ok()) return cert.status();
  StatusOr<std::string> key = wire::ReadPem(options.tls_key, "tls-key", "PRIVATE KEY");
  if (!key.ok()) return key.status();
  grpc::SslServerCredentialsOptions ssl(GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
  ssl.pem_key_cert_pairs.push_back({*key, *cert});
  if (!options.tls_client_ca.empty()) {
    StatusOr<std::string> ca = wire::ReadPem(options.tls_client_ca, "tls-client-ca", "CERTIFICATE");
    if (!ca.ok()) return ca.status();
    ssl.pem_root_certs = *ca;
    ssl.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  return grpc::SslServerCredentials(ssl);
}

void ReflectionOption::UpdatePlugins(
    std::vector<std::unique_ptr<grpc::ServerBuilderPlugin>>* plugins) {
  const std::string name = grpc::reflection::ProtoServerReflectionPlugin().name();
  std::erase_if(*plugins, [&](const auto& plugin) { return plugin->name() == name; });
  if (enabled_)
    plugins->push_back(std::make_unique<grpc::reflection::ProtoServerReflectionPlugin>());
}

}  // namespace vantage::server
