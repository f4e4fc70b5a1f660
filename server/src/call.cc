#include "call.h"

#include <spdlog/spdlog.h>

namespace vantage::server {

Call::Call(Services& services, grpc::CallbackServerContext* context, std::string session_id)
    : services_(services),
      stop_(StopFor(context)),
      received_(std::chrono::steady_clock::now()),
      session_id_(std::move(session_id)) {}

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

void LogCall(const char* method, const std::string& session_id, const Status& status, double ms) {
  const std::string& session = session_id.empty() ? std::string("-") : session_id;
  if (status.ok()) {
    spdlog::info("rpc={} session={} status=OK ms={:.2f}", method, session, ms);
  } else {
    spdlog::info("rpc={} session={} status={} ms={:.2f} error=\"{}\"", method, session,
                 StatusCodeName(status.code()), ms, status.message());
  }
}

}  // namespace vantage::server
