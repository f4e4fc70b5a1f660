#include "planner_service.h"

#include <google/protobuf/descriptor.h>

#include <stdexcept>
#include <string>

#include "handlers/handlers.h"

namespace vantage::server {

namespace {

const google::protobuf::ServiceDescriptor& ServiceDescriptor() {
  const google::protobuf::ServiceDescriptor* service =
      google::protobuf::DescriptorPool::generated_pool()->FindServiceByName(
          v1::ViewPlanner::service_full_name());
  if (service == nullptr) throw std::logic_error("vantage.v1.ViewPlanner is not linked in");
  return *service;
}

}  // namespace

PlannerService::PlannerService(SessionStore& sessions, WorkQueue& work, ThreadPool& pool,
                               ServiceLimits limits, const Authenticator* auth,
                               ServerMetrics* metrics)
    : work_(work), planner_(pool), services_{sessions, planner_, pool, limits, auth, metrics} {
  RouteProtobufLogs();
  Unary("CreateSession", &handlers::CreateSession);
  Unary("GetSession", &handlers::GetSession);
  Unary("ListSessions", &handlers::ListSessions);
  Unary("DeleteSession", &handlers::DeleteSession);
  Unary("IntegrateScan", &handlers::IntegrateScan);
  Unary("PlanViews", &handlers::PlanViews);
  Unary("PlanPath", &handlers::PlanPath);
  Unary("EvaluateViews", &handlers::EvaluateViews);
  Unary("ListMethods", &handlers::ListMethods);
  ServerStream("ExportModel", &handlers::ExportModel);
  ServerStream("GetVoxels", &handlers::GetVoxels);
  ClientStream("ImportModel", &handlers::ImportModel);
  // A method left out would be served by the generated synchronous stub (UNIMPLEMENTED).
  if (registered_methods_ != ServiceDescriptor().method_count()) {
    throw std::logic_error("PlannerService registers " + std::to_string(registered_methods_) +
                           " methods; the proto has " +
                           std::to_string(ServiceDescriptor().method_count()));
  }
}

int PlannerService::MethodIndex(const char* method) {
  const google::protobuf::MethodDescriptor* found = ServiceDescriptor().FindMethodByName(method);
  if (found == nullptr) throw std::logic_error(std::string("no method ") + method);
  ++registered_methods_;
  return found->index();
}

template <typename Request, typename Response>
void PlannerService::Unary(const char* method, UnaryHandler<Request, Response> handler) {
  MarkMethodRawCallback(
      MethodIndex(method),
      new grpc::internal::CallbackUnaryHandler<grpc::ByteBuffer, grpc::ByteBuffer>(
          [this, method, handler](grpc::CallbackServerContext* context,
                                  const grpc::ByteBuffer* request, grpc::ByteBuffer* response) {
            return RunUnary(services_, work_, context, method, request, response, handler);
          }));
}

template <typename Request, typename Message>
void PlannerService::ServerStream(const char* method, StreamHandler<Request, Message> handler) {
  MarkMethodRawCallback(
      MethodIndex(method),
      new grpc::internal::CallbackServerStreamingHandler<grpc::ByteBuffer, grpc::ByteBuffer>(
          [this, method, handler](grpc::CallbackServerContext* context,
                                  const grpc::ByteBuffer* request) {
            return StreamCall<Request, Message>::Start(services_, work_, context, method, request,
                                                       handler);
          }));
}

template <typename Request, typename Response>
void PlannerService::ClientStream(const char* method, SinkFactory<Request, Response> factory) {
  MarkMethodRawCallback(
      MethodIndex(method),
      new grpc::internal::CallbackClientStreamingHandler<grpc::ByteBuffer, grpc::ByteBuffer>(
          [this, method, factory](grpc::CallbackServerContext* context,
                                  grpc::ByteBuffer* response) {
            return ClientStreamCall<Request, Response>::Start(services_, work_, context, method,
                                                              response, factory);
          }));
}

}  // namespace vantage::server
