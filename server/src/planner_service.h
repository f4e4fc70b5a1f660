// The ViewPlanner service: each RPC is registered here, in one place, as its handler
// (handlers/<rpc>.cc) behind the one call wrapper (call.h).
#pragma once

#include <grpcpp/grpcpp.h>

#include "call.h"
#include "vantage/v1/planner.grpc.pb.h"

namespace vantage::server {

class PlannerService final : public v1::ViewPlanner::CallbackService {
 public:
  // `auth` (null: no auth file) outlives the service.
  PlannerService(SessionStore& sessions, WorkQueue& work, ThreadPool& pool, ServiceLimits limits,
                 const Authenticator* auth);

  // Frees the planner's buffers kept between plans (when no session is left).
  void ReleaseScratch() const { planner_.ReleaseScratch(); }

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
  grpc::ServerReadReactor<v1::ImportModelChunk>* ImportModel(grpc::CallbackServerContext* context,
                                                             v1::Session* response) override;

 private:
  template <typename Request, typename Response>
  grpc::ServerUnaryReactor* Unary(grpc::CallbackServerContext* context, const char* method,
                                  const std::string& session_id, const Request* request,
                                  Response* response, UnaryHandler<Request, Response> handler) {
    return RunUnary(services_, work_, context, method, session_id, request, response, handler);
  }
  template <typename Request, typename Message>
  grpc::ServerWriteReactor<Message>* Stream(grpc::CallbackServerContext* context,
                                            const char* method, const std::string& session_id,
                                            const Request* request,
                                            StreamHandler<Request, Message> handler) {
    return StreamCall<Request, Message>::Start(services_, work_, context, method, session_id,
                                               request, handler);
  }

  WorkQueue& work_;
  Planner planner_;
  Services services_;
};

}  // namespace vantage::server
