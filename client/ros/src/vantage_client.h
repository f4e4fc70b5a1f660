// The bridge's client of vantage-server: a channel (plaintext or TLS, with a bearer token), one
// session, and each call's status as text. It speaks the service's own messages. This header
// is C++17 (the ROS-facing code includes it); its implementation uses the wire library.
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "vantage/v1/planner.grpc.pb.h"

namespace vantage::ros_bridge {

struct ClientOptions {
  std::string address = "127.0.0.1:50051";
  std::string tls_ca;  // PEM files; all empty: plaintext
  std::string tls_cert;
  std::string tls_key;
  std::string token;        // bearer token; empty: none
  double timeout_s = 30.0;  // each call's deadline
};

// What a call gave: ok, or the server's (or the channel's) status as one line.
struct CallResult {
  bool ok = true;
  std::string message;
  // NOT_FOUND for the session: the server lost it (an idle timeout, a restart without a state
  // directory). The client has forgotten it, so the next session-on-demand makes a new one.
  bool session_lost = false;
};

class VantageClient {
 public:
  // invalid_argument-like failures (an unreadable TLS file) leave *error set and return null.
  static std::unique_ptr<VantageClient> Make(const ClientOptions& options, std::string* error);
  ~VantageClient();

  // A new session; the old one, if any, is deleted once the new one exists (a creation that
  // fails keeps the old session and its model).
  CallResult CreateSession(const v1::SessionConfig& config);
  bool has_session() const;
  std::string session_id() const;

  // Each fills in the session id; the scans are numbered so a resent one counts once.
  CallResult Integrate(v1::IntegrateScanRequest request, v1::IntegrateScanResponse* response);
  CallResult Plan(v1::PlanViewsRequest request, v1::PlanViewsResponse* response);
  CallResult Evaluate(v1::EvaluateViewsRequest request, v1::EvaluateViewsResponse* response);
  CallResult Voxels(v1::GetVoxelsRequest request, std::vector<v1::VoxelBatch>* batches);
  CallResult Session(v1::Session* session);
  // The model as an OctoMap file (.ot when the path ends so, else .bt) at `path`, written to a
  // temporary file beside it and renamed, so that a reader never sees half a file.
  CallResult Export(const std::string& path);

 private:
  VantageClient(const ClientOptions& options, std::shared_ptr<grpc::ChannelCredentials> creds);
  void Prepare(grpc::ClientContext* context, const std::string& session) const;
  CallResult Result(const grpc::Status& status, const char* call) const;
  // Result, and a session the server does not have (NOT_FOUND) is forgotten.
  CallResult SessionResult(const grpc::Status& status, const char* call,
                           const std::string& session);

  ClientOptions options_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::ViewPlanner::Stub> stub_;
  mutable std::mutex mutex_;  // guards session_id_ and next_sequence_
  std::string session_id_;
  std::uint64_t next_sequence_ = 1;
};

}  // namespace vantage::ros_bridge
