// The fixture of the handler tests (service_test.cc, service_limits_test.cc): a server over an
// in-process channel, and one helper per call.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "service_helpers.h"

namespace vantage::server {

// Outside an anonymous namespace: the two files' tests share one fixture type.
class ServiceTest : public ::testing::Test {
 protected:
  void StartServer(ServerOptions options = {}) {
    options.listen = "127.0.0.1:0";
    if (options.threads == 0) options.threads = 2;
    server_ = VantageServer::Start(options).value();
    stub_ = v1::ViewPlanner::NewStub(server_->InProcessChannel());
  }
  void SetUp() override { StartServer(); }

  std::string Create(const v1::SessionConfig& config = test::SmallConfig()) {
    grpc::ClientContext context;
    v1::CreateSessionRequest request;
    *request.mutable_config() = config;
    v1::Session session;
    const grpc::Status status = stub_->CreateSession(&context, request, &session);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return session.session_id();
  }
  grpc::Status Integrate(const v1::IntegrateScanRequest& request,
                         v1::IntegrateScanResponse* response = nullptr) {
    grpc::ClientContext context;
    v1::IntegrateScanResponse ignored;
    return stub_->IntegrateScan(&context, request, response ? response : &ignored);
  }
  grpc::Status Plan(const v1::PlanViewsRequest& request, v1::PlanViewsResponse* response) {
    grpc::ClientContext context;
    return stub_->PlanViews(&context, request, response);
  }
  v1::Session Get(const std::string& id) {
    grpc::ClientContext context;
    v1::GetSessionRequest request;
    request.set_session_id(id);
    v1::Session session;
    EXPECT_TRUE(stub_->GetSession(&context, request, &session).ok());
    return session;
  }
  v1::PlanViewsRequest PlanRequest(const std::string& id, int count = 16) {
    v1::PlanViewsRequest request;
    request.set_session_id(id);
    request.mutable_synthesis()->set_name("view_sphere");
    (*request.mutable_synthesis()->mutable_params())["count"] = std::to_string(count);
    request.mutable_metric()->set_name("fig");
    return request;
  }

  std::unique_ptr<VantageServer> server_;
  std::unique_ptr<v1::ViewPlanner::Stub> stub_;
};

// The series of a unary method's calls handled with `code` in a scrape's text.
inline std::string HandledLine(const std::string& method, const std::string& code) {
  return "grpc_server_handled_total{grpc_code=\"" + code + "\",grpc_method=\"" + method +
         "\",grpc_service=\"vantage.v1.ViewPlanner\",grpc_type=\"unary\"}";
}

// The value of the sample whose name and labels are `series` in the text.
inline double ValueOf(const std::string& text, const std::string& series) {
  const std::size_t at = text.find("\n" + series + " ");  // a sample's line, not # HELP's
  if (at == std::string::npos) return -1;
  return std::stod(text.substr(at + series.size() + 2));
}

inline void ExpectStatus(const grpc::Status& status, grpc::StatusCode code,
                         const std::string& text) {
  EXPECT_EQ(status.error_code(), code) << status.error_message();
  EXPECT_THAT(status.error_message(), ::testing::HasSubstr(text));
}

}  // namespace vantage::server
