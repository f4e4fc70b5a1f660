// Handler tests over an in-process channel: session and message caps, deadlines and
// cancellation reaching the planner, many clients at once, idle sessions evicted.
#include <sstream>
#include <thread>

#include "service_fixture.h"

namespace vantage::server {
namespace {

using test::SphereScan;

TEST_F(ServiceTest, SessionCapIsResourceExhausted) {
  ServerOptions options;
  options.max_sessions = 2;
  StartServer(options);
  Create();
  Create();
  grpc::ClientContext context;
  v1::CreateSessionRequest request;
  v1::Session session;
  ExpectStatus(stub_->CreateSession(&context, request, &session),
               grpc::StatusCode::RESOURCE_EXHAUSTED, "maximum of 2 sessions");
}

TEST_F(ServiceTest, MessagesOverTheSizeLimitAreResourceExhausted) {
  ServerOptions options;
  options.max_message_mb = 1;
  StartServer(options);
  const std::string id = Create();
  v1::IntegrateScanRequest request = SphereScan(id, Vec3(1, 0, 0));
  request.set_points(PointsToBytes(std::vector<Vec3>(100'000, Vec3(0, 0, 1))));  // 1.2 MB
  EXPECT_EQ(Integrate(request).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(Get(id).stats().scans(), 0u);
}

TEST_F(ServiceTest, DeadlineStopsAPlanMidway) {
  const std::string id = Create(v1::SessionConfig());  // 1 cm, 160 x 120 rays
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(1, 0, 0), 160, 120)).ok());
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(100));
  v1::PlanViewsResponse response;
  const grpc::Status status = stub_->PlanViews(&context, PlanRequest(id, 5000), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  // The session is still there and answers.
  EXPECT_EQ(Get(id).session_id(), id);
}

TEST_F(ServiceTest, CancellationStopsAPlan) {
  const std::string id = Create(v1::SessionConfig());
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(1, 0, 0), 160, 120)).ok());
  grpc::ClientContext context;
  v1::PlanViewsResponse response;
  grpc::Status status;
  std::thread caller(
      [&] { status = stub_->PlanViews(&context, PlanRequest(id, 5000), &response); });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  context.TryCancel();
  caller.join();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(Get(id).session_id(), id);
}

TEST_F(ServiceTest, ManyClientsOnDistinctSessionsGetConsistentResults) {
  constexpr int kClients = 16;
  std::vector<double> best(kClients, -1);
  std::vector<std::thread> clients;
  for (int c = 0; c < kClients; ++c) {
    clients.emplace_back([&, c] {
      const std::string id = Create();
      if (!Integrate(SphereScan(id, Vec3(1, 0, 0))).ok()) return;
      v1::PlanViewsResponse response;
      if (Plan(PlanRequest(id), &response).ok() && response.views_size() > 0) {
        best[c] = response.views(0).score();
      }
    });
  }
  for (std::thread& client : clients) client.join();
  for (int c = 0; c < kClients; ++c) EXPECT_EQ(best[c], best[0]) << c;
  EXPECT_GT(best[0], 0);
}

TEST_F(ServiceTest, ClientsSharingASessionSeeAConsistentModel) {
  const std::string shared = Create();
  const std::string sequential = Create();
  const std::vector<Vec3> eyes = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  std::vector<std::thread> clients;
  std::atomic<int> failures{0};
  for (const Vec3& eye : eyes) {
    clients.emplace_back([&, eye] {
      if (!Integrate(SphereScan(shared, eye)).ok()) ++failures;
      v1::PlanViewsResponse response;
      if (!Plan(PlanRequest(shared), &response).ok() || response.views_size() == 0) ++failures;
    });
  }
  for (std::thread& client : clients) client.join();
  EXPECT_EQ(failures.load(), 0);
  for (const Vec3& eye : eyes) ASSERT_TRUE(Integrate(SphereScan(sequential, eye)).ok());
  // Below the clamping bounds log-odds updates commute: any order gives the same map.
  v1::ModelStats a = Get(shared).stats();
  v1::ModelStats b = Get(sequential).stats();
  EXPECT_EQ(a.scans(), 4u);
  EXPECT_EQ(a.occupied(), b.occupied());
  EXPECT_EQ(a.free(), b.free());
  EXPECT_EQ(a.frontier_unknown(), b.frontier_unknown());
}

TEST_F(ServiceTest, IdleSessionsAreEvicted) {
  ServerOptions options;
  options.session_ttl_s = 0.2;
  StartServer(options);
  const std::string id = Create();
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  grpc::StatusCode code = grpc::StatusCode::OK;
  while (code == grpc::StatusCode::OK && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // longer than the ttl
    grpc::ClientContext context;
    v1::GetSessionRequest request;
    request.set_session_id(id);
    v1::Session session;
    code = stub_->GetSession(&context, request, &session).error_code();
  }
  EXPECT_EQ(code, grpc::StatusCode::NOT_FOUND);
}

}  // namespace
}  // namespace vantage::server
