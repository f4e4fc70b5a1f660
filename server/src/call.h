// The one call wrapper: every RPC, unary or streaming, runs its handler on the work queue (never
// on a gRPC thread) through here. It owns the exception guard (an exception becomes INTERNAL, is
// logged, and the server keeps serving), the deadline and cancellation (a stop predicate for core),
// the status mapping and the log line.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>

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
  const Authenticator* auth = nullptr;  // null: no auth file, every caller anonymous
};

// One call as its handler sees it.
class Call {
 public:
  Call(Services& services, grpc::CallbackServerContext* context, std::string session_id);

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

 private:
  Services& services_;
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
// (what came from the request cut short).
void LogCall(const char* method, const Call& call, const Status& status);
// At debug level, the moment a worker takes the call up (tests wait for it instead of sleeping).
void LogStart(const char* method, const Call& call);

template <typename Request, typename Response>
using UnaryHandler = Status (*)(Call& call, const Request& request, Response* response);

// Starts a unary call: the handler runs on the work queue, then the call finishes with its status.
template <typename Request, typename Response>
grpc::ServerUnaryReactor* RunUnary(Services& services, WorkQueue& work,
                                   grpc::CallbackServerContext* context, const char* method,
                                   const std::string& session_id, const Request* request,
                                   Response* response, UnaryHandler<Request, Response> handler) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  auto call = std::make_shared<Call>(services, context, session_id);
  work.Submit([reactor, call, method, request, response, handler]() {
    LogStart(method, *call);
    Status status = Guarded(method, [&] {
      VANTAGE_RETURN_IF_ERROR(call->authenticated());
      VANTAGE_RETURN_IF_ERROR(PollStop(call->stop()));  // it may have waited in the queue
      return handler(*call, *request, response);
    });
    LogCall(method, *call, status);
    reactor->Finish(wire::ToGrpcStatus(status));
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

// A server-streaming call: the handler makes the source on the work queue; each message is made
// there too, after the client took the one before.
template <typename Request, typename Message>
class StreamCall final : public grpc::ServerWriteReactor<Message> {
 public:
  static StreamCall* Start(Services& services, WorkQueue& work,
                           grpc::CallbackServerContext* context, const char* method,
                           const std::string& session_id, const Request* request,
                           StreamHandler<Request, Message> handler) {
    auto* stream = new StreamCall(services, work, context, method, session_id);
    work.Submit([stream, request, handler]() {
      stream->status_ = Guarded(stream->method_, [&] {
        VANTAGE_RETURN_IF_ERROR(stream->call_.authenticated());
        VANTAGE_RETURN_IF_ERROR(PollStop(stream->call_.stop()));
        StatusOr<std::unique_ptr<MessageSource<Message>>> source = handler(stream->call_, *request);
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
      this->Finish(wire::ToGrpcStatus(status_));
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
             const char* method, const std::string& session_id)
      : call_(services, context, session_id), work_(work), method_(method) {}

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
        return Status::Ok();
      });
    }
    if (!status_.ok()) {
      source_.reset();
      this->Finish(wire::ToGrpcStatus(status_));
    } else if (more) {
      this->StartWrite(&message_);
    } else {
      source_.reset();
      this->Finish(grpc::Status::OK);
    }
  }

  Call call_;
  WorkQueue& work_;
  const char* method_;
  Status status_;
  std::unique_ptr<MessageSource<Message>> source_;
  Message message_;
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

// A client-streaming call: messages go to the sink as they come; its answer is made on the work
// queue; the guard, the deadline and the log line as for every call.
template <typename Request, typename Response>
class ClientStreamCall final : public grpc::ServerReadReactor<Request> {
 public:
  static ClientStreamCall* Start(Services& services, WorkQueue& work,
                                 grpc::CallbackServerContext* context, const char* method,
                                 Response* response, SinkFactory<Request, Response> factory) {
    auto* call = new ClientStreamCall(services, work, context, method, response);
    if (!call->call_.authenticated().ok()) {  // nothing of the stream is read
      call->status_ = call->call_.authenticated();
      call->Finish(wire::ToGrpcStatus(call->status_));
      return call;
    }
    call->sink_ = factory(call->call_);
    call->StartRead(&call->message_);
    return call;
  }

  void OnReadDone(bool ok) override {
    if (ok) {
      status_ = Guarded(method_, [&] {
        VANTAGE_RETURN_IF_ERROR(PollStop(call_.stop()));
        return sink_->Add(message_);
      });
      if (!status_.ok()) {
        this->Finish(wire::ToGrpcStatus(status_));
        return;
      }
      message_.Clear();
      this->StartRead(&message_);
      return;
    }
    // The client has sent everything (or went away: the call is cancelled then).
    work_.Submit([this] {
      status_ = Guarded(method_, [&] {
        VANTAGE_RETURN_IF_ERROR(PollStop(call_.stop()));
        return sink_->Finish(call_, response_);
      });
      sink_.reset();
      this->Finish(wire::ToGrpcStatus(status_));
    });
  }

  void OnDone() override {
    LogCall(method_, call_, status_);
    delete this;
  }

 private:
  ClientStreamCall(Services& services, WorkQueue& work, grpc::CallbackServerContext* context,
                   const char* method, Response* response)
      : call_(services, context, ""), work_(work), method_(method), response_(response) {}

  Call call_;
  WorkQueue& work_;
  const char* method_;
  Response* response_;
  Status status_;
  std::unique_ptr<MessageSink<Request, Response>> sink_;
  Request message_;
};

}  // namespace vantage::server
