// The ViewPlanner service: each RPC is registered here, in one place, as its handler
// (handlers/<rpc>.cc) behind the one call wrapper (call.h). Every method takes its request as bytes
// and the wrapper parses it, so that a request that does not parse is answered INVALID_ARGUMENT
// rather than gRPC's UNIMPLEMENTED (request_bytes.h).
#pragma once

#include <grpcpp/grpcpp.h>

#include "call.h"
#include "vantage/v1/planner.grpc.pb.h"

namespace vantage::server {

class PlannerService final : public v1::ViewPlanner::Service {
 public:
  // `auth` (null: no auth file) outlives the service.
  // `metrics` (null: none kept) outlives it too.
  PlannerService(SessionStore& sessions, WorkQueue& work, ThreadPool& pool, ServiceLimits limits,
                 const Authenticator* auth, ServerMetrics* metrics = nullptr);

  // Frees the planner's buffers kept between plans (when no session is left).
  void ReleaseScratch() const { planner_.ReleaseScratch(); }
  // Requests whose bytes did not parse, since the start.
  std::uint64_t unparsable_requests() const {
    return services_.unparsable_requests.load(std::memory_order_relaxed);
  }

 private:
  template <typename Request, typename Response>
  void Unary(const char* method, UnaryHandler<Request, Response> handler);
  template <typename Request, typename Message>
  void ServerStream(const char* method, StreamHandler<Request, Message> handler);
  template <typename Request, typename Response>
  void ClientStream(const char* method, SinkFactory<Request, Response> factory);
  // The method's index in the service (its order in the proto); throws for a name it lacks.
  int MethodIndex(const char* method);

  WorkQueue& work_;
  Planner planner_;
  Services services_;
  int registered_methods_ = 0;
};

}  // namespace vantage::server
