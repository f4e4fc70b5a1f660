// The one call wrapper: every RPC, unary or streaming, runs its handler on the work queue (never
// on a gRPC thread) through here. It owns the exception guard (an exception becomes INTERNAL, is
// logged, and the server keeps serving), the deadline and cancellation (a stop predicate for core),
// the status mapping and the log line.
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "metrics/server_metrics.h"
#include "request_bytes.h"
#include "security/auth.h"
#include "session_store.h"
#include "vantage/planner.h"
#include "vantage/thread_pool.h"
#include "vantage/wire/status_mapping.h"
#include "work_queue.h"

namespace vantage::server {

struct ServiceLimits {
  EngineKind default_engine = EngineKind::kFast;
  std::size_t max_points = 5'000'000;       // per scan
  std::size_t max_evaluated_views = 10000;  // per EvaluateViews call
  std::size_t export_chunk_bytes = 1 << 20;
  std::size_t max_import_bytes = std::size_t(1) << 30;  // an imported model file at most
  std::uint32_t default_voxel_batch = 65536;
  std::size_t max_message_bytes = std::size_t(64) << 20;  // every answer fits in this
  double max_ray_m = 20;            // rays outside the workspace region are cut to this
  std::uint64_t max_plan_rays = 0;  // candidates x rays a PlanViews or EvaluateViews may trace
};

// What every handler works with; it outlives the calls.
struct Services {
  SessionStore& sessions;
  const Planner& planner;
  ThreadPool& pool;
  ServiceLimits limits;
  const Authenticator* auth = nullptr;                // null: no auth file, every caller anonymous
  ServerMetrics* metrics = nullptr;                   // null: none kept
  std::atomic<std::uint64_t> unparsable_requests{0};  // requests whose bytes did not parse
};

// One call as its handler sees it.
class Call {
 public:
  // Counts the call as started (the metrics' grpc_server_started_total).
  Call(Services& services, grpc::CallbackServerContext* context, const char* method);

  Services& services() const { return services_; }
  SessionStore& sessions() const { return services_.sessions; }
  const ServiceLimits& limits() const { return services_.limits; }
  // The client's deadline and cancellation, for core's long computations.
  const StopCheck& stop() const { return stop_; }
  // When the call arrived (before it waited for a worker).
  std::chrono::steady_clock::time_point received() const { return received_; }
  double MillisecondsSinceReceived() const;
  // The session the log line names (set by handlers that learn it, as CreateSession does).
  void set_session_id(std::string id) { session_id_ = std::move(id); }
  const std::string& session_id() const { return session_id_; }
  // Who is calling, and whether the call's credentials were good (checked before any work).
  const Tenant& tenant() const { return tenant_; }
  const Status& authenticated() const { return authenticated_; }
  // The method's index in the metrics (-1: none kept).
  int method_index() const { return method_index_; }

 private:
  Services& services_;
  int method_index_ = -1;
  StopCheck stop_;
  std::chrono::steady_clock::time_point received_;
  std::string session_id_;
  Tenant tenant_;
  Status authenticated_;
};

// The client's deadline and cancellation as a stop predicate.
StopCheck StopFor(grpc::CallbackServerContext* context);

// Runs `body` guarded: a thrown exception becomes an internal status, logged with the method.
Status Guarded(const char* method, const std::function<Status()>& body);

// One line per call: method, tenant, session, status, milliseconds, and the error when it failed
// (what came from the request cut short); and the call counted as handled in the metrics.
void LogCall(const char* method, const Call& call, const Status& status);
// At debug level, the moment a worker takes the call up (tests wait for it instead of sleeping).
void LogStart(const char* method, const Call& call);
// A request whose bytes did not parse (the call's own line follows with the error).
void LogUnparsable(const char* method, std::uint64_t so_far);

// The session a request names, for the log line (empty when its type names none).
template <typename Request>
std::string SessionIdOf(const Request& request) {
  if constexpr (requires { request.session_id(); }) {
    return std::string(request.session_id());
  } else {
    return std::string();
  }
}

// Parses the request's bytes for `call`: on failure the status says so and the service counts it.
template <typename Request>
Status ParseFor(const char* method, Call& call, const grpc::ByteBuffer& bytes, Request* request) {
  const Status parsed = ParseRequest(bytes, request);
  if (!parsed.ok()) {
    LogUnparsable(method,
                  call.services().unparsable_requests.fetch_add(1, std::memory_order_relaxed) + 1);
    return parsed;
  }
  if (call.session_id().empty()) call.set_session_id(SessionIdOf(*request));
  return Status::Ok();
}

template <typename Request, typename Response>
using UnaryHandler = Status (*)(Call& call, const Request& request, Response* response);

// Starts a unary call: on the work queue the request is parsed, the handler runs and its answer
// is serialized; then the call finishes with its status.
template <typename Request, typename Response>
grpc::ServerUnaryReactor* RunUnary(Services& services, WorkQueue& work,
                                   grpc::CallbackServerContext* context, const char* method,
                                   const grpc::ByteBuffer* request_bytes,
                                   grpc::ByteBuffer* response_bytes,
                                   UnaryHandler<Request, Response> handler) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  struct State {
    State(Services& services, grpc::CallbackServerContext* context, const char* method)
        : call(services, context, method) {}
    Call call;
    Request request;
    Response response;
  };
  auto state = std::make_shared<State>(services, context, method);
  work.Submit([reactor, state, method, request_bytes, response_bytes, handler]() {
    Call& call = state->call;
    Status status = Guarded(method, [&] {
      VANTAGE_RETURN_IF_ERROR(call.authenticated());
      VANTAGE_RETURN_IF_ERROR(ParseFor(method, call, *request_bytes, &state->request));
      LogStart(method, call);
      VANTAGE_RETURN_IF_ERROR(PollStop(call.stop()));  // it may have waited in the queue
      VANTAGE_RETURN_IF_ERROR(handler(call, state->request, &state->response));
      return SerializeAnswer(state->response, response_bytes);
    });
    LogCall(method, call, status);
    reactor->Finish(wire::ToGrpcStatus(status, Request::descriptor()));
  });
  return reactor;
}

// A server stream's messages, made one at a time as the client takes them (flow control): the
// stream never holds more than one message.
template <typename Message>
class MessageSource {
 public:
  virtual ~MessageSource() = default;
  // The next message into `message` (cleared): true if there was one, false at the end. An error
  // ends the stream with it.
  virtual StatusOr<bool> Next(Message* message) = 0;
};

template <typename Request, typename Message>
using StreamHandler = StatusOr<std::unique_ptr<MessageSource<Message>>> (*)(Call& call,
                                                                            const Request& request);

// A server-streaming call: the request is parsed and the handler makes the source on the work
// queue; each message is made (and serialized) there too, after the client took the one before.
template <typename Request, typename Message>
class StreamCall final : public grpc::ServerWriteReactor<grpc::ByteBuffer> {
 public:
  static StreamCall* Start(Services& services, WorkQueue& work,
                           grpc::CallbackServerContext* context, const char* method,
                           const grpc::ByteBuffer* request_bytes,
                           StreamHandler<Request, Message> handler) {
    auto* stream = new StreamCall(services, work, context, method);
    work.Submit([stream, request_bytes, handler]() {
      stream->status_ = Guarded(stream->method_, [&] {
        VANTAGE_RETURN_IF_ERROR(stream->call_.authenticated());
        VANTAGE_RETURN_IF_ERROR(
            ParseFor(stream->method_, stream->call_, *request_bytes, &stream->request_));
        LogStart(stream->method_, stream->call_);
        VANTAGE_RETURN_IF_ERROR(PollStop(stream->call_.stop()));
        StatusOr<std::unique_ptr<MessageSource<Message>>> source =
            handler(stream->call_, stream->request_);
        if (!source.ok()) return source.status();
        stream->source_ = std::move(*source);
        return Status::Ok();
      });
      stream->WriteNext();
    });
    return stream;
  }

  void OnWriteDone(bool ok) override {
    if (!ok) {
      status_ = Status::Cancelled("the client went away during the stream");
      this->Finish(wire::ToGrpcStatus(status_, Request::descriptor()));
      return;
    }
    work_.Submit([this] { WriteNext(); });
  }

  void OnDone() override {
    LogCall(method_, call_, status_);
    delete this;
  }

 private:
  StreamCall(Services& services, WorkQueue& work, grpc::CallbackServerContext* context,
             const char* method)
      : call_(services, context, method), work_(work), method_(method) {}

  // On a worker: the next message, or the end. Finish or StartWrite is the last use of `this`.
  void WriteNext() {
    bool more = false;
    if (status_.ok()) {
      status_ = Guarded(method_, [&] {
        VANTAGE_RETURN_IF_ERROR(PollStop(call_.stop()));
        message_.Clear();
        StatusOr<bool> next = source_->Next(&message_);
        if (!next.ok()) return next.status();
        more = *next;
        return more ? SerializeAnswer(message_, &wire_) : Status::Ok();
      });
    }
    if (!status_.ok()) {
      source_.reset();
      this->Finish(wire::ToGrpcStatus(status_, Request::descriptor()));
    } else if (more) {
      this->StartWrite(&wire_);
    } else {
      source_.reset();
      this->Finish(grpc::Status::OK);
    }
  }

  Call call_;
  WorkQueue& work_;
  const char* method_;
  Status status_;
  Request request_;
  std::unique_ptr<MessageSource<Message>> source_;
  Message message_;
  grpc::ByteBuffer wire_;  // message_, serialized
};

// A client-streaming call's receiving end: each message as it arrives (on a gRPC thread, so light
// work only), then the answer once the client has sent all (on a worker).
template <typename Request, typename Response>
class MessageSink {
 public:
  virtual ~MessageSink() = default;
  virtual Status Add(const Request& message) = 0;
  virtual Status Finish(Call& call, Response* response) = 0;
};

template <typename Request, typename Response>
using SinkFactory = std::unique_ptr<MessageSink<Request, Response>> (*)(Call& call);

// A client-streaming call: messages are parsed and go to the sink as they come; its answer is
// made and serialized on the work queue; the guard, the deadline and the log line as for every
// call.
template <typename Request, typename Response>
class ClientStreamCall final : public grpc::ServerReadReactor<grpc::ByteBuffer> {
 public:
  static ClientStreamCall* Start(Services& services, WorkQueue& work,
                                 grpc::CallbackServerContext* context, const char* method,
                                 grpc::ByteBuffer* response,
                                 SinkFactory<Request, Response> factory) {
    auto* call = new ClientStreamCall(services, work, context, method, response);
    if (!call->call_.authenticated().ok()) {  // nothing of the stream is read
      call->status_ = call->call_.authenticated();
      call->Finish(wire::ToGrpcStatus(call->status_, Request::descriptor()));
      return call;
    }
    call->sink_ = factory(call->call_);
    call->StartRead(&call->wire_);
    return call;
  }

  void OnReadDone(bool ok) override {
    if (ok) {
      status_ = Guarded(method_, [&] {
        VANTAGE_RETURN_IF_ERROR(PollStop(call_.stop()));
        VANTAGE_RETURN_IF_ERROR(ParseFor(method_, call_, wire_, &message_));
        return sink_->Add(message_);
      });
      if (!status_.ok()) {
        this->Finish(wire::ToGrpcStatus(status_, Request::descriptor()));
        return;
      }
      message_.Clear();
      wire_.Clear();
      this->StartRead(&wire_);
      return;
    }
    // The client has sent everything (or went away: the call is cancelled then).
    work_.Submit([this] {
      status_ = Guarded(method_, [&] {
        VANTAGE_RETURN_IF_ERROR(PollStop(call_.stop()));
        VANTAGE_RETURN_IF_ERROR(sink_->Finish(call_, &answer_));
        return SerializeAnswer(answer_, response_);
      });
      sink_.reset();
      this->Finish(wire::ToGrpcStatus(status_, Request::descriptor()));
    });
  }

  void OnDone() override {
    LogCall(method_, call_, status_);
    delete this;
  }

 private:
  ClientStreamCall(Services& services, WorkQueue& work, grpc::CallbackServerContext* context,
                   const char* method, grpc::ByteBuffer* response)
      : call_(services, context, method), work_(work), method_(method), response_(response) {}

  Call call_;
  WorkQueue& work_;
  const char* method_;
  grpc::ByteBuffer* response_;
  Response answer_;
  Status status_;
  std::unique_ptr<MessageSink<Request, Response>> sink_;
  grpc::ByteBuffer wire_;  // the message being read
  Request message_;
};

}  // namespace vantage::server
