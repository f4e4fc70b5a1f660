// The ViewPlanner service: thin handlers (validate, convert, call core, convert back, finish)
// whose work runs on a WorkQueue, never on gRPC's threads.
#pragma once

#include <grpcpp/grpcpp.h>

#include <functional>
#include <string>

#include "session_store.h"
#include "vantage/planner.h"
#include "vantage/thread_pool.h"
#include "vantage/v1/planner.grpc.pb.h"
#include "work_queue.h"

namespace vantage::server {

struct ServiceLimits {
  EngineKind default_engine = EngineKind::kFast;
  std::size_t max_points = 5'000'000;       // per scan
  std::size_t max_evaluated_views = 10000;  // per EvaluateViews call
  std::size_t export_chunk_bytes = 1 << 20;
};

class PlannerService final : public v1::ViewPlanner::CallbackService {
 public:
  PlannerService(SessionStore& sessions, WorkQueue& work, ThreadPool& pool, ServiceLimits limits);

  grpc::ServerUnaryReactor* CreateSession(grpc::CallbackServerContext* context,
                                          const v1::CreateSessionRequest* request,
                                          v1::Session* response) override;
  grpc::ServerUnaryReactor* GetSession(grpc::CallbackServerContext* context,
                                       const v1::GetSessionRequest* request,
                                       v1::Session* response) override;
  grpc::ServerUnaryReactor* ListSessions(grpc::CallbackServerContext* context,
                                         const v1::ListSessionsRequest* request,
                                         v1::ListSessionsResponse* response) override;
  grpc::ServerUnaryReactor* DeleteSession(grpc::CallbackServerContext* context,
                                          const v1::DeleteSessionRequest* request,
                                          v1::DeleteSessionResponse* response) override;
  grpc::ServerUnaryReactor* IntegrateScan(grpc::CallbackServerContext* context,
                                          const v1::IntegrateScanRequest* request,
                                          v1::IntegrateScanResponse* response) override;
  grpc::ServerUnaryReactor* PlanViews(grpc::CallbackServerContext* context,
                                      const v1::PlanViewsRequest* request,
                                      v1::PlanViewsResponse* response) override;
  grpc::ServerUnaryReactor* EvaluateViews(grpc::CallbackServerContext* context,
                                          const v1::EvaluateViewsRequest* request,
                                          v1::EvaluateViewsResponse* response) override;
  grpc::ServerUnaryReactor* ListMethods(grpc::CallbackServerContext* context,
                                        const v1::ListMethodsRequest* request,
                                        v1::ListMethodsResponse* response) override;
  grpc::ServerWriteReactor<v1::ModelChunk>* ExportModel(
      grpc::CallbackServerContext* context, const v1::ExportModelRequest* request) override;
  grpc::ServerWriteReactor<v1::VoxelBatch>* GetVoxels(grpc::CallbackServerContext* context,
                                                      const v1::GetVoxelsRequest* request) override;

 private:
  // Runs body on the work queue, then finishes the call with its status and logs one line
  // naming the session (body may set it, as CreateSession does).
  grpc::ServerUnaryReactor* RunUnary(grpc::CallbackServerContext* context, const char* method,
                                     std::string session_id,
                                     std::function<Status(std::string& log_session)> body);

  SessionStore& sessions_;
  WorkQueue& work_;
  ThreadPool& pool_;
  Planner planner_;
  ServiceLimits limits_;
};

// The client's deadline and cancellation as a stop predicate for core.
StopCheck StopFor(grpc::CallbackServerContext* context);

}  // namespace vantage::server
