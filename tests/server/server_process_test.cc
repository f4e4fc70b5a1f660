// The real vantage-server binary over loopback TCP: start-up, flags and config file, graceful
// shutdown on SIGTERM.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <thread>

#include "service_helpers.h"

namespace vantage::server {
namespace {

using test::ServerProcess;

TEST(ServerProcess, ServesOverTcpAndStopsGracefullyOnSigterm) {
  ServerProcess server(
      {"--listen", "127.0.0.1:0", "--threads", "2", "--grace-period", "5", "--log-level", "debug"});
  ASSERT_GT(server.port(), 0) << server.first_line();
  auto stub = server.Stub();
  grpc::ClientContext create_context;
  v1::CreateSessionRequest create;
  *create.mutable_config() = test::SmallConfig();
  v1::Session session;
  ASSERT_TRUE(stub->CreateSession(&create_context, create, &session).ok());
  grpc::ClientContext scan_context;
  v1::IntegrateScanResponse scanned;
  ASSERT_TRUE(stub->IntegrateScan(&scan_context,
                                  test::SphereScan(session.session_id(), Vec3(1, 0, 0)), &scanned)
                  .ok());

  // A plan in flight when SIGTERM arrives still completes within the grace period.
  v1::PlanViewsRequest plan;
  plan.set_session_id(session.session_id());
  (*plan.mutable_synthesis()->mutable_params())["count"] = "400";
  grpc::Status plan_status;
  v1::PlanViewsResponse planned;
  std::thread caller([&] {
    grpc::ClientContext context;
    plan_status = stub->PlanViews(&context, plan, &planned);
  });
  // In flight: a worker has taken the plan up (the debug line), however busy the machine is.
  EXPECT_TRUE(server.WaitForStderr("rpc=PlanViews session=" + session.session_id() + " started"));
  EXPECT_EQ(server.StopWith(SIGTERM), 0);
  caller.join();
  EXPECT_TRUE(plan_status.ok()) << plan_status.error_message();
  EXPECT_EQ(planned.views_size(), 10);
  const std::string log = server.Stderr();
  EXPECT_THAT(log, ::testing::HasSubstr("rpc=CreateSession session=" + session.session_id()));
  EXPECT_THAT(log, ::testing::HasSubstr("rpc=PlanViews"));
  EXPECT_THAT(log, ::testing::HasSubstr("received Terminated"));
  EXPECT_THAT(log, ::testing::HasSubstr("stopped"));
}

TEST(ServerProcess, ProbeReportsHealth) {
  ServerProcess server({"--listen", "127.0.0.1:0", "--threads", "1"});
  ASSERT_GT(server.port(), 0);
  const std::string address = "127.0.0.1:" + std::to_string(server.port());
  ServerProcess healthy({"--probe", address});
  EXPECT_EQ(healthy.first_line(), address + " SERVING\n");
  EXPECT_EQ(healthy.Wait(), 0);
  EXPECT_EQ(server.StopWith(SIGTERM), 0);
  ServerProcess gone({"--probe", address});
  EXPECT_EQ(gone.Wait(), 1);
  EXPECT_THAT(gone.Stderr(), ::testing::HasSubstr("--probe"));
}

TEST(ServerProcess, ReadsAYamlConfigAndFlagsWin) {
  const std::string path = ::testing::TempDir() + "/vantage_server_test.yaml";
  std::ofstream(path) << "listen: 127.0.0.1:1\nmax_sessions: 1\nlog-level: debug\n";
  ServerProcess server({"--config", path, "--listen", "127.0.0.1:0"});
  ASSERT_GT(server.port(), 1) << server.first_line();
  auto stub = server.Stub();
  for (int i = 0; i < 2; ++i) {
    grpc::ClientContext context;
    v1::Session session;
    const grpc::Status status = stub->CreateSession(&context, {}, &session);
    EXPECT_EQ(status.error_code(),
              i == 0 ? grpc::StatusCode::OK : grpc::StatusCode::RESOURCE_EXHAUSTED);
  }
  EXPECT_EQ(server.StopWith(SIGINT), 0);
}

TEST(ServerProcess, BadOptionsExitWithAMessage) {
  const std::string path = ::testing::TempDir() + "/vantage_server_bad.yaml";
  std::ofstream(path) << "listen: 127.0.0.1:0\nmax_sesions: 3\n";
  ServerProcess bad_file({"--config", path});
  EXPECT_EQ(bad_file.Wait(), 2);
  EXPECT_THAT(bad_file.Stderr(), ::testing::HasSubstr("unknown key 'max-sesions'"));
  ServerProcess bad_flag({"--log-level", "loud"});
  EXPECT_EQ(bad_flag.Wait(), 2);
  EXPECT_THAT(bad_flag.Stderr(), ::testing::HasSubstr("log-level"));
}

}  // namespace
}  // namespace vantage::server
