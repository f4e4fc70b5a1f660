#include "planner_service.h"

#include "handlers/handlers.h"

namespace vantage::server {

PlannerService::PlannerService(SessionStore& sessions, WorkQueue& work, ThreadPool& pool,
                               ServiceLimits limits, const Authenticator* auth)
    : work_(work), planner_(pool), services_{sessions, planner_, pool, limits, auth} {}

grpc::ServerUnaryReactor* PlannerService::CreateSession(grpc::CallbackServerContext* context,
                                                        const v1::CreateSessionRequest* request,
                                                        v1::Session* response) {
  return Unary(context, "CreateSession", "", request, response, &handlers::CreateSession);
}

grpc::ServerUnaryReactor* PlannerService::GetSession(grpc::CallbackServerContext* context,
                                                     const v1::GetSessionRequest* request,
                                                     v1::Session* response) {
  return Unary(context, "GetSession", request->session_id(), request, response,
               &handlers::GetSession);
}

grpc::ServerUnaryReactor* PlannerService::ListSessions(grpc::CallbackServerContext* context,
                                                       const v1::ListSessionsRequest* request,
                                                       v1::ListSessionsResponse* response) {
  return Unary(context, "ListSessions", "", request, response, &handlers::ListSessions);
}

grpc::ServerUnaryReactor* PlannerService::DeleteSession(grpc::CallbackServerContext* context,
                                                        const v1::DeleteSessionRequest* request,
                                                        v1::DeleteSessionResponse* response) {
  return Unary(context, "DeleteSession", request->session_id(), request, response,
               &handlers::DeleteSession);
}

grpc::ServerUnaryReactor* PlannerService::IntegrateScan(grpc::CallbackServerContext* context,
                                                        const v1::IntegrateScanRequest* request,
                                                        v1::IntegrateScanResponse* response) {
  return Unary(context, "IntegrateScan", request->session_id(), request, response,
               &handlers::IntegrateScan);
}

grpc::ServerUnaryReactor* PlannerService::PlanViews(grpc::CallbackServerContext* context,
                                                    const v1::PlanViewsRequest* request,
                                                    v1::PlanViewsResponse* response) {
  return Unary(context, "PlanViews", request->session_id(), request, response,
               &handlers::PlanViews);
}

grpc::ServerUnaryReactor* PlannerService::EvaluateViews(grpc::CallbackServerContext* context,
                                                        const v1::EvaluateViewsRequest* request,
                                                        v1::EvaluateViewsResponse* response) {
  return Unary(context, "EvaluateViews", request->session_id(), request, response,
               &handlers::EvaluateViews);
}

grpc::ServerUnaryReactor* PlannerService::ListMethods(grpc::CallbackServerContext* context,
                                                      const v1::ListMethodsRequest* request,
                                                      v1::ListMethodsResponse* response) {
  return Unary(context, "ListMethods", "", request, response, &handlers::ListMethods);
}

grpc::ServerWriteReactor<v1::ModelChunk>* PlannerService::ExportModel(
    grpc::CallbackServerContext* context, const v1::ExportModelRequest* request) {
  return Stream(context, "ExportModel", request->session_id(), request, &handlers::ExportModel);
}

grpc::ServerWriteReactor<v1::VoxelBatch>* PlannerService::GetVoxels(
    grpc::CallbackServerContext* context, const v1::GetVoxelsRequest* request) {
  return Stream(context, "GetVoxels", request->session_id(), request, &handlers::GetVoxels);
}

grpc::ServerReadReactor<v1::ImportModelChunk>* PlannerService::ImportModel(
    grpc::CallbackServerContext* context, v1::Session* response) {
  return ClientStreamCall<v1::ImportModelChunk, v1::Session>::Start(
      services_, work_, context, "ImportModel", response, &handlers::ImportModel);
}

}  // namespace vantage::server
