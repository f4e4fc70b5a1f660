#include "call.h"

#include <spdlog/spdlog.h>

#include "vantage/wire/status_mapping.h"

namespace vantage::server {

Call::Call(Services& services, grpc::CallbackServerContext* context, const char* method)
    : services_(services), stop_(StopFor(context)), received_(std::chrono::steady_clock::now()) {
  if (services.metrics != nullptr) {
    method_index_ = services.metrics->MethodIndex(method);
    services.metrics->Started(method_index_);
  }
  if (services.auth == nullptr) return;
  const auto& metadata = context->client_metadata();
  const auto found = metadata.find("authorization");
  const std::string_view authorization =
      found == metadata.end() ? std::string_view()
                              : std::string_view(found->second.data(), found->second.size());
  StatusOr<Tenant> tenant = services.auth->Authenticate(authorization);
  if (tenant.ok()) {
    tenant_ = std::move(*tenant);
  } else {
    authenticated_ = tenant.status();
  }
}

double Call::MillisecondsSinceReceived() const {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - received_)
      .count();
}

StopCheck StopFor(grpc::CallbackServerContext* context) {
  const std::chrono::system_clock::time_point deadline = context->deadline();
  return [context, deadline]() {
    if (std::chrono::system_clock::now() >= deadline) {
      return Status::DeadlineExceeded("the client's deadline passed");
    }
    if (context->IsCancelled()) return Status::Cancelled("the client cancelled the call");
    return Status::Ok();
  };
}

Status Guarded(const char* method, const std::function<Status()>& body) {
  try {
    return body();
  } catch (const std::exception& error) {
    // A broken invariant or an exhausted resource (bad_alloc): reported to this call only.
    spdlog::error("rpc={} failed with an exception: {}", method, error.what());
    return Status::Internal(std::string("internal error: ") + error.what());
  } catch (...) {
    spdlog::error("rpc={} failed with an exception of unknown type", method);
    return Status::Internal("internal error");
  }
}

namespace {

std::string LoggedSession(const Call& call) {
  return call.session_id().empty() ? std::string("-") : wire::Bounded(call.session_id());
}

}  // namespace

void LogStart(const char* method, const Call& call) {
  if (ServerMetrics* metrics = call.services().metrics) {
    metrics->queue_wait_seconds.Observe(call.MillisecondsSinceReceived() / 1000.0);
  }
  spdlog::debug("rpc={} session={} started", method, LoggedSession(call));
}

void LogUnparsable(const char* method, std::uint64_t so_far) {
  spdlog::warn("rpc={} a request that does not parse ({} unparsable requests so far)", method,
               so_far);
}

void LogCall(const char* method, const Call& call, const Status& status) {
  const std::string session = LoggedSession(call);
  const double ms = call.MillisecondsSinceReceived();
  if (ServerMetrics* metrics = call.services().metrics) {
    metrics->Handled(call.method_index(), wire::ToGrpcCode(status.code()), ms / 1000.0);
  }
  if (status.ok()) {
    spdlog::info("rpc={} session={} tenant={} status=OK ms={:.2f}", method, session,
                 call.tenant().LogName(), ms);
  } else {
    spdlog::info("rpc={} session={} tenant={} status={} ms={:.2f} error=\"{}\"", method, session,
                 call.tenant().LogName(), StatusCodeName(status.code()), ms,
                 wire::Bounded(status.message(), 400));
  }
}

}  // namespace vantage::server
