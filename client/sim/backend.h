// Where vantage-sim's planning happens: a vantage-server over gRPC, or core in this process. Both
// are reconstruction backends, so the loop (core's Reconstructor) is the same for both.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vantage/session.h"
#include "vantage/wire/credentials.h"

namespace vantage::sim_client {

class Backend : public ReconstructionBackend {
 public:
  virtual Status CreateSession(const SessionConfig& config) = 0;
  // A new session whose model starts as an OctoMap file (its resolution replaces the config's).
  virtual Status ImportSession(const SessionConfig& config, const std::string& file_data,
                               ModelFormat format) = 0;
  // Goes on with a session the server already holds (after a restart, say).
  virtual Status AttachSession(const std::string& session_id) = 0;
  // Centres of the occupied workspace voxels.
  virtual StatusOr<std::vector<Vec3>> OccupiedCentres() = 0;
  // The model as an OctoMap .bt file.
  virtual Status ExportModel(const std::string& path) = 0;
  // The session's id (empty in process, or without a session).
  virtual std::string SessionId() const = 0;
  // Ends the session.
  virtual void Close() = 0;
  // Leaves the session when the backend goes (a server's session outlives the client).
  virtual void Keep() {}
};

// core in this process, on a pool of `threads` (0: one per core).
std::unique_ptr<Backend> MakeInProcessBackend(std::size_t threads = 0);
// How a client reaches a secured server: TLS files (none: plaintext) and a bearer token (empty:
// none).
struct ClientSecurity {
  wire::TlsFiles tls;
  std::string token;
};
// A vantage-server at `address`; unavailable servers fail at CreateSession with a clear message.
std::unique_ptr<Backend> MakeGrpcBackend(const std::string& address);
// The same over TLS and with a token; a TLS file that cannot be read is invalid_argument.
StatusOr<std::unique_ptr<Backend>> MakeGrpcBackend(const std::string& address,
                                                   const ClientSecurity& security);

}  // namespace vantage::sim_client
