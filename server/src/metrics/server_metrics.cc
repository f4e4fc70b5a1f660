#include "metrics/server_metrics.h"

#include <google/protobuf/descriptor.h>

#include <cstring>
#include <map>
#include <stdexcept>

#include "security/auth.h"
#include "session_store.h"
#include "vantage/v1/planner.grpc.pb.h"

namespace vantage::server {

const char* GrpcCodeLabel(grpc::StatusCode code) {
  static constexpr const char* kNames[ServerMetrics::kCodes] = {
      "OK",       "Canceled",       "Unknown",          "InvalidArgument",   "DeadlineExceeded",
      "NotFound", "AlreadyExists",  "PermissionDenied", "ResourceExhausted", "FailedPrecondition",
      "Aborted",  "OutOfRange",     "Unimplemented",    "Internal",          "Unavailable",
      "DataLoss", "Unauthenticated"};
  const int index = int(code);
  return index >= 0 && index < ServerMetrics::kCodes ? kNames[index] : "Unknown";
}

ServerMetrics::ServerMetrics() : service_(v1::ViewPlanner::service_full_name()) {
  const google::protobuf::ServiceDescriptor* service =
      google::protobuf::DescriptorPool::generated_pool()->FindServiceByName(service_);
  if (service == nullptr) throw std::logic_error(service_ + " is not linked in");
  for (int i = 0; i < service->method_count(); ++i) {
    const google::protobuf::MethodDescriptor* method = service->method(i);
    auto entry = std::make_unique<Method>();
    entry->name = method->name();
    entry->type = method->client_streaming()
                      ? (method->server_streaming() ? "bidi_stream" : "client_stream")
                      : (method->server_streaming() ? "server_stream" : "unary");
    methods_.push_back(std::move(entry));
  }
}

int ServerMetrics::MethodIndex(const char* method) const {
  for (std::size_t i = 0; i < methods_.size(); ++i) {
    if (std::strcmp(methods_[i]->name.c_str(), method) == 0) return int(i);
  }
  return -1;
}

void ServerMetrics::Started(int method) {
  if (method >= 0) methods_[std::size_t(method)]->started.Add();
}

void ServerMetrics::Handled(int method, grpc::StatusCode code, double seconds) {
  if (method < 0) return;
  Method& entry = *methods_[std::size_t(method)];
  const int index = int(code) >= 0 && int(code) < kCodes ? int(code) : int(grpc::UNKNOWN);
  entry.handled[std::size_t(index)].Add();
  entry.handling_seconds.Observe(seconds);
}

namespace {

void RenderGrpc(const std::string& service, const auto& methods, metrics::TextWriter* out) {
  // Handled is read before started, so that a scrape never shows a call handled and not started.
  std::vector<std::array<std::uint64_t, ServerMetrics::kCodes>> handled(methods.size());
  for (std::size_t i = 0; i < methods.size(); ++i) {
    for (int code = 0; code < ServerMetrics::kCodes; ++code) {
      handled[i][std::size_t(code)] = methods[i]->handled[std::size_t(code)].Value();
    }
  }
  out->Family("grpc_server_started_total", "counter",
              "Total number of RPCs started on the server.");
  for (const auto& method : methods) {
    out->Sample(
        "grpc_server_started_total",
        {{"grpc_method", method->name}, {"grpc_service", service}, {"grpc_type", method->type}},
        method->started.Value());
  }
  out->Family("grpc_server_handled_total", "counter",
              "Total number of RPCs completed on the server, regardless of success or failure.");
  for (std::size_t i = 0; i < methods.size(); ++i) {
    for (int code = 0; code < ServerMetrics::kCodes; ++code) {
      out->Sample("grpc_server_handled_total",
                  {{"grpc_code", GrpcCodeLabel(grpc::StatusCode(code))},
                   {"grpc_method", methods[i]->name},
                   {"grpc_service", service},
                   {"grpc_type", methods[i]->type}},
                  handled[i][std::size_t(code)]);
    }
  }
  out->Family("grpc_server_handling_seconds", "histogram",
              "Histogram of response latency (seconds) of gRPC that had been application-level "
              "handled by the server.");
  for (const auto& method : methods) {
    out->HistogramSamples(
        "grpc_server_handling_seconds",
        {{"grpc_method", method->name}, {"grpc_service", service}, {"grpc_type", method->type}},
        method->handling_seconds);
  }
}

void RenderCounter(const char* name, const char* help, const metrics::Counter& counter,
                   metrics::TextWriter* out) {
  out->Family(name, "counter", help);
  out->Sample(name, {}, counter.Value());
}

void RenderHistogram(const char* name, const char* help, const metrics::Histogram& histogram,
                     metrics::TextWriter* out) {
  out->Family(name, "histogram", help);
  out->HistogramSamples(name, {}, histogram);
}

void RenderSessions(const SessionStore& store, const Authenticator* auth,
                    metrics::TextWriter* out) {
  struct TenantFigures {
    std::uint64_t sessions = 0;
    std::uint64_t bytes = 0;
  };
  std::map<std::string, TenantFigures> tenants;
  std::vector<Tenant> known = auth != nullptr ? auth->Tenants() : std::vector<Tenant>();
  for (const Tenant& tenant : known) tenants[tenant.name];
  Tenant everyone;
  everyone.admin = true;
  for (const std::shared_ptr<Session>& session : store.List(everyone)) {
    TenantFigures& figures = tenants[session->tenant()];
    ++figures.sessions;
    figures.bytes += session->memory_bytes();
  }
  out->Family("vantage_sessions", "gauge", "Live sessions, by tenant (empty: no auth file).");
  for (const auto& [tenant, figures] : tenants) {
    out->Sample("vantage_sessions", {{"tenant", tenant}}, figures.sessions);
  }
  out->Family("vantage_session_memory_bytes", "gauge",
              "Memory accounted to the live sessions, by tenant.");
  for (const auto& [tenant, figures] : tenants) {
    out->Sample("vantage_session_memory_bytes", {{"tenant", tenant}}, figures.bytes);
  }
  out->Family("vantage_memory_reserved_bytes", "gauge",
              "Memory the server's budget has given out: the sessions' and what work in progress "
              "set aside.");
  out->Sample("vantage_memory_reserved_bytes", {{"budget", "server"}}, store.MemoryInUse());
  out->Family("vantage_memory_budget_bytes", "gauge",
              "The memory budgets (--max-memory-mb for the server, --max-session-mb for one "
              "session; 0: none).");
  out->Sample("vantage_memory_budget_bytes", {{"budget", "server"}}, store.budget().server);
  out->Sample("vantage_memory_budget_bytes", {{"budget", "session"}}, store.budget().session);
  if (known.empty()) return;
  out->Family("vantage_tenant_quota", "gauge",
              "Each tenant's quotas from the auth file: sessions and memory bytes (0: none of its "
              "own).");
  for (const Tenant& tenant : known) {
    out->Sample("vantage_tenant_quota", {{"tenant", tenant.name}, {"quota", "sessions"}},
                std::uint64_t(tenant.max_sessions));
    out->Sample("vantage_tenant_quota", {{"tenant", tenant.name}, {"quota", "memory_bytes"}},
                std::uint64_t(tenant.max_memory_mb) << 20);
  }
}

}  // namespace

std::string ServerMetrics::Render(const SessionStore& sessions, const Authenticator* auth) const {
  metrics::TextWriter out;
  RenderGrpc(service_, methods_, &out);
  RenderSessions(sessions, auth, &out);
  RenderHistogram("vantage_queue_wait_seconds",
                  "Time calls waited for a worker thread after they arrived.", queue_wait_seconds,
                  &out);
  RenderHistogram("vantage_plan_synthesis_seconds", "PlanViews: synthesising the candidates.",
                  plan_synthesis_seconds, &out);
  RenderHistogram("vantage_plan_evaluation_seconds", "PlanViews: evaluating the candidates.",
                  plan_evaluation_seconds, &out);
  RenderCounter("vantage_voxel_visits_total",
                "Voxels visited by the rays of planned and evaluated views.", voxel_visits, &out);
  RenderCounter("vantage_scans_integrated_total", "Scans integrated (duplicates not counted).",
                scans_integrated, &out);
  RenderCounter("vantage_scan_points_total", "End points of the integrated scans.", scan_points,
                &out);
  RenderCounter("vantage_scan_warnings_total",
                "Warnings given with integrated scans (what looks like a caller's mistake).",
                scan_warnings, &out);
  RenderCounter("vantage_journal_writes_total", "Scan records appended to session journals.",
                state.journal_writes, &out);
  RenderCounter("vantage_journal_bytes_total", "Bytes appended to session journals.",
                state.journal_bytes, &out);
  RenderHistogram("vantage_journal_fsync_seconds",
                  "Time to make a journal durable (fdatasync; every append with --fsync always, "
                  "the flusher's with interval).",
                  state.fsync_seconds, &out);
  RenderCounter("vantage_compactions_total", "Session snapshots written (journal compactions).",
                state.compactions, &out);
  RenderCounter("vantage_compaction_failures_total", "Compactions that failed (tried again later).",
                state.compaction_failures, &out);
  RenderCounter("vantage_sessions_recovered_total",
                "Sessions brought back from the state directory at start.", sessions_recovered,
                &out);
  RenderCounter("vantage_sessions_quarantined_total",
                "Sessions of the state directory that could not be read back (moved to "
                "quarantine).",
                state.quarantined, &out);
  RenderCounter("vantage_evictions_total", "Idle sessions evicted after --session-ttl-s.",
                evictions, &out);
  return out.text();
}

}  // namespace vantage::server
