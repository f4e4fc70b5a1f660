// A client's channel credentials: plaintext, TLS against a CA, or TLS with a client certificate
// (mTLS); and bearer tokens as call metadata.
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "vantage/status.h"

namespace vantage::wire {

struct TlsFiles {
  std::string ca;    // PEM CA that signed the server's certificate; empty: plaintext
  std::string cert;  // the client's certificate chain (mTLS), with `key`
  std::string key;
};

// Plaintext when `files` is all empty, else TLS. A file that is missing, unreadable or not PEM,
// or a cert without a key, is invalid_argument naming the option (tls-ca, tls-cert, tls-key).
StatusOr<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentialsFor(const TlsFiles& files);

// The contents of a PEM file that holds a `-----BEGIN ...<kind>-----` block; the error names
// `option` and the path.
StatusOr<std::string> ReadPem(const std::string& path, const std::string& option,
                              const std::string& kind);

// The `authorization` metadata of a bearer token.
inline constexpr char kAuthorizationKey[] = "authorization";
std::string BearerValue(const std::string& token);

}  // namespace vantage::wire
