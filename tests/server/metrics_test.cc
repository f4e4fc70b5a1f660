// Prometheus metrics: the primitives' known answers (buckets are "less than or equal", the text
// format's escaping), the gRPC server metrics counting the calls made, and the HTTP listener
// (the text served, tokens with an auth file).
#include "metrics/metrics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "metrics/server_metrics.h"
#include "service_fixture.h"

// Last: a macro of its headers (OpenSSL's) breaks Eigen's when they come first.
#include <httplib.h>

namespace vantage::server {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(Metrics, HistogramBucketsHoldWhatIsAtOrBelowTheirBound) {
  metrics::Histogram histogram({0.005, 0.025, 1});
  for (double value : {0.003, 0.005, 0.02, 20.0}) histogram.Observe(value);
  const metrics::Histogram::Snapshot snapshot = histogram.Read();
  EXPECT_EQ(snapshot.cumulative, (std::vector<std::uint64_t>{2, 3, 3, 4}));
  EXPECT_DOUBLE_EQ(snapshot.sum, 20.028);
  EXPECT_THROW(metrics::Histogram({1, 0.5}), std::logic_error);
}

TEST(Metrics, TheTextFormatHasHelpTypeAndEscapedLabels) {
  metrics::TextWriter out;
  out.Family("things_total", "counter", "Things, counted\nby line.");
  out.Sample("things_total", {{"kind", "a \"quoted\" \\ name"}}, std::uint64_t(3));
  metrics::Histogram histogram({0.005, 0.5});
  histogram.Observe(0.25);
  out.Family("wait_seconds", "histogram", "Waits.");
  out.HistogramSamples("wait_seconds", {{"queue", "q"}}, histogram);
  EXPECT_EQ(out.text(),
            "# HELP things_total Things, counted\\nby line.\n"
            "# TYPE things_total counter\n"
            "things_total{kind=\"a \\\"quoted\\\" \\\\ name\"} 3\n"
            "# HELP wait_seconds Waits.\n"
            "# TYPE wait_seconds histogram\n"
            "wait_seconds_bucket{queue=\"q\",le=\"0.005\"} 0\n"
            "wait_seconds_bucket{queue=\"q\",le=\"0.5\"} 1\n"
            "wait_seconds_bucket{queue=\"q\",le=\"+Inf\"} 1\n"
            "wait_seconds_sum{queue=\"q\"} 0.25\n"
            "wait_seconds_count{queue=\"q\"} 1\n");
}

TEST_F(ServiceTest, TheGrpcMetricsCountTheCallsMade) {
  const std::string id = Create();
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(Integrate(test::SphereScan(id, Vec3(1, 0, 0.3))).ok());
  v1::IntegrateScanRequest bad = test::SphereScan(id, Vec3(1, 0, 0.3));
  bad.mutable_sensor_pose()->mutable_orientation()->set_w(2);
  EXPECT_FALSE(Integrate(bad).ok());
  v1::PlanViewsResponse planned;
  ASSERT_TRUE(Plan(PlanRequest(id), &planned).ok());
  Get(id);  // the last call: its line is logged before Get returns, and so it is counted
  const std::string text = server_->metrics().Render(server_->sessions());
  EXPECT_EQ(ValueOf(text, HandledLine("CreateSession", "OK")), 1);
  EXPECT_EQ(ValueOf(text, HandledLine("IntegrateScan", "OK")), 3);
  EXPECT_EQ(ValueOf(text, HandledLine("IntegrateScan", "InvalidArgument")), 1);
  EXPECT_EQ(ValueOf(text, HandledLine("PlanViews", "OK")), 1);
  EXPECT_EQ(ValueOf(text, HandledLine("ListMethods", "OK")), 0);
  EXPECT_EQ(ValueOf(text,
                    "grpc_server_started_total{grpc_method=\"IntegrateScan\",grpc_service="
                    "\"vantage.v1.ViewPlanner\",grpc_type=\"unary\"}"),
            4);
  EXPECT_EQ(ValueOf(text,
                    "grpc_server_handling_seconds_count{grpc_method=\"IntegrateScan\","
                    "grpc_service=\"vantage.v1.ViewPlanner\",grpc_type=\"unary\"}"),
            4);
  EXPECT_THAT(text, HasSubstr("grpc_type=\"server_stream\""));  // ExportModel, GetVoxels
  EXPECT_EQ(ValueOf(text, "vantage_scans_integrated_total"), 3);
  EXPECT_EQ(ValueOf(text, "vantage_sessions{tenant=\"\"}"), 1);
  EXPECT_EQ(ValueOf(text, "vantage_voxel_visits_total"), double(planned.voxel_visits()));
  EXPECT_EQ(ValueOf(text, "vantage_plan_evaluation_seconds_count"), 1);
  EXPECT_GT(ValueOf(text, "vantage_session_memory_bytes{tenant=\"\"}"), 0);
  EXPECT_THAT(text, Not(HasSubstr(id)));  // no label names a session
}

// A server on loopback with its metrics listener on a free port.
ServerOptions WithMetrics() {
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.threads = 2;
  options.metrics_listen = "127.0.0.1:0";
  return options;
}

std::string Folder() {
  const std::string folder =
      ::testing::TempDir() + "/vantage_metrics_test_" + std::to_string(::getpid());
  std::filesystem::create_directories(folder);
  return folder;
}

TEST(MetricsListener, ServesTheTextOverHttp) {
  ServerOptions options = WithMetrics();
  auto server = VantageServer::Start(options).value();
  ASSERT_NE(server->metrics_listener(), nullptr);
  httplib::Client client("127.0.0.1", server->metrics_listener()->port());
  const httplib::Result result = client.Get("/metrics");
  ASSERT_TRUE(result) << httplib::to_string(result.error());
  EXPECT_EQ(result->status, 200);
  EXPECT_THAT(result->get_header_value("Content-Type"), HasSubstr("version=0.0.4"));
  EXPECT_THAT(result->body, HasSubstr("# TYPE grpc_server_handled_total counter"));
  EXPECT_EQ(client.Get("/other")->status, 404);
}

TEST(MetricsListener, WithAnAuthFileOnlyAnAdminsTokenSeesThem) {
  const std::string auth = Folder() + "/auth.yaml";
  std::ofstream(auth) << "tenants:\n  - name: alice\n    token_sha256: "
                      << test::TokenSha256Hex("alice-token") << "\n    max_sessions: 2"
                      << "\n  - name: root\n    token_sha256: "
                      << test::TokenSha256Hex("root-token") << "\n    admin: true\n";
  ServerOptions options = WithMetrics();
  options.auth_file = auth;
  auto server = VantageServer::Start(options).value();
  httplib::Client client("127.0.0.1", server->metrics_listener()->port());
  const httplib::Result anonymous = client.Get("/metrics");
  ASSERT_TRUE(anonymous);
  EXPECT_EQ(anonymous->status, 401);
  EXPECT_THAT(anonymous->body, Not(HasSubstr("grpc_server")));
  const httplib::Result alice = client.Get("/metrics", {{"Authorization", "Bearer alice-token"}});
  EXPECT_EQ(alice->status, 403);
  EXPECT_THAT(alice->body, HasSubstr("not an admin"));
  const httplib::Result root = client.Get("/metrics", {{"Authorization", "Bearer root-token"}});
  EXPECT_EQ(root->status, 200);
  EXPECT_THAT(root->body, HasSubstr("grpc_server_started_total"));
  // Every tenant of the file, with its quotas, though none has a session yet.
  EXPECT_THAT(root->body, HasSubstr("vantage_sessions{tenant=\"alice\"} 0\n"));
  EXPECT_THAT(root->body,
              HasSubstr("vantage_tenant_quota{tenant=\"alice\",quota=\"sessions\"} 2\n"));
}

// The viewer's API: a session's summary, its voxels as float32 triples, bad parameters named,
// and without an auth file loopback callers only (by address and by the Host they name).
TEST(ViewerApi, ServesSessionsAndVoxelsToLoopbackAndRefusesRebinding) {
  ServerOptions options = WithMetrics();
  auto server = VantageServer::Start(options).value();
  auto stub = v1::ViewPlanner::NewStub(server->InProcessChannel());
  v1::CreateSessionRequest create;
  *create.mutable_config() = test::SmallConfig();
  v1::Session session;
  {
    grpc::ClientContext context;
    ASSERT_TRUE(stub->CreateSession(&context, create, &session).ok());
  }
  {
    grpc::ClientContext context;
    v1::IntegrateScanResponse scanned;
    ASSERT_TRUE(stub->IntegrateScan(
                        &context, test::SphereScan(session.session_id(), Vec3(1, 0, 0.3)), &scanned)
                    .ok());
  }
  httplib::Client client("127.0.0.1", server->metrics_listener()->port());
  const httplib::Result list = client.Get("/api/sessions");
  ASSERT_TRUE(list);
  EXPECT_EQ(list->status, 200);
  EXPECT_THAT(list->body, HasSubstr("\"id\":\"" + session.session_id() + "\""));
  EXPECT_THAT(list->body, HasSubstr("\"scans\":1"));
  const std::string voxels = "/api/sessions/" + session.session_id() + "/voxels";
  const httplib::Result occupied = client.Get(voxels);
  ASSERT_TRUE(occupied);
  EXPECT_EQ(occupied->status, 200);
  const std::size_t count = std::stoul(occupied->get_header_value("X-Voxel-Count"));
  EXPECT_GT(count, 0u);
  EXPECT_EQ(occupied->body.size(), count * 12);
  // Coarser: fewer cells, each twice the voxel.
  const httplib::Result coarse = client.Get(voxels + "?coarsen=2");
  EXPECT_LT(std::stoul(coarse->get_header_value("X-Voxel-Count")), count);
  EXPECT_DOUBLE_EQ(std::stod(coarse->get_header_value("X-Voxel-Size")),
                   2 * std::stod(occupied->get_header_value("X-Voxel-Size")));
  EXPECT_EQ(client.Get(voxels + "?class=free")->status, 400);
  EXPECT_EQ(client.Get(voxels + "?coarsen=0")->status, 400);
  EXPECT_EQ(client.Get(voxels + "?class=%FF")->status, 400);
  EXPECT_EQ(client.Get("/api/sessions/0123456789abcdef0123456789abcdef")->status, 404);
  const httplib::Result rebound = client.Get("/api/sessions", {{"Host", "evil.example:9464"}});
  EXPECT_EQ(rebound->status, 403);
  EXPECT_THAT(rebound->body, Not(HasSubstr(session.session_id())));
}

TEST(MetricsListener, ABadAddressIsRefusedNamingTheOption) {
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.metrics_listen = "nowhere";
  const auto started = VantageServer::Start(options);
  ASSERT_FALSE(started.ok());
  EXPECT_THAT(started.status().message(), HasSubstr("metrics-listen must be HOST:PORT"));
}

}  // namespace
}  // namespace vantage::server
