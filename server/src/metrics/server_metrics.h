// What vantage-server counts for Prometheus: the gRPC server metrics under the names
// go-grpc-prometheus and its kin use (grpc_server_started_total, grpc_server_handled_total,
// grpc_server_handling_seconds), and Vantage's own (vantage_*). Updates are relaxed atomic adds;
// the session gauges are read from the store at scrape time. No label names a session (their
// number is unbounded); tenants are bounded by the auth file.
#pragma once

#include <grpcpp/support/status_code_enum.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "metrics/metrics.h"

namespace vantage::server {

class Authenticator;
class SessionStore;

// The state directory's work (state/ counts it).
struct StateMetrics {
  metrics::Counter journal_writes;
  metrics::Counter journal_bytes;
  metrics::Histogram fsync_seconds{metrics::Histogram::ShortBuckets()};
  metrics::Counter compactions;
  metrics::Counter compaction_failures;
  metrics::Counter quarantined;
};

class ServerMetrics {
 public:
  static constexpr int kCodes = 17;  // grpc::StatusCode OK .. UNAUTHENTICATED

  ServerMetrics();

  // The method's index among the service's (from its descriptor), -1 for a name it lacks.
  int MethodIndex(const char* method) const;
  void Started(int method);
  void Handled(int method, grpc::StatusCode code, double seconds);

  // Phases of a plan, seconds.
  metrics::Histogram queue_wait_seconds{metrics::Histogram::ShortBuckets()};
  metrics::Histogram plan_synthesis_seconds{metrics::Histogram::LatencyBuckets()};
  metrics::Histogram plan_evaluation_seconds{metrics::Histogram::LatencyBuckets()};
  metrics::Counter voxel_visits;
  metrics::Counter scans_integrated;
  metrics::Counter scan_points;
  metrics::Counter scan_warnings;
  metrics::Counter sessions_recovered;
  metrics::Counter evictions;
  StateMetrics state;

  // The text of a scrape: the counters, and the store's sessions and memory by tenant.
  // `auth` (null: no auth file) gives every tenant, with its quotas, sessions or not.
  std::string Render(const SessionStore& sessions, const Authenticator* auth = nullptr) const;

 private:
  struct Method {
    std::string name;
    std::string type;  // unary, client_stream, server_stream, bidi_stream
    metrics::Counter started;
    std::array<metrics::Counter, kCodes> handled;
    metrics::Histogram handling_seconds{metrics::Histogram::LatencyBuckets()};
  };
  std::vector<std::unique_ptr<Method>> methods_;
  std::string service_;
};

// The code's name as grpc-go spells it (OK, InvalidArgument, ...): the grpc_code label.
const char* GrpcCodeLabel(grpc::StatusCode code);

}  // namespace vantage::server
