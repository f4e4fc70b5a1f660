#include "reconstruction.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "server.h"
#include "vantage/sim/objects.h"

namespace vantage::sim_client {
namespace {

SimConfig SmallConfig() {
  SimConfig config;
  config.object = "torus";
  config.size = 0.3;
  config.resolution = 0.02;
  config.width = 48;
  config.height = 36;
  config.max_views = 4;
  config.synthesis_params = {{"count", "24"}};
  config.coverage_samples = 5000;
  return config;
}

TEST(Reconstruction, CoverageGrowsAndBothBackendsAgree) {
  const SimConfig config = SmallConfig();
  const sim::Mesh mesh = sim::LoadObject(config.object, config.size).value();

  std::unique_ptr<Backend> local = MakeInProcessBackend(2);
  const SimResult in_process = RunReconstruction(config, mesh, *local).value();

  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.threads = 2;
  auto server = server::VantageServer::Start(options).value();
  std::unique_ptr<Backend> remote = MakeGrpcBackend("127.0.0.1:" + std::to_string(server->port()));
  const SimResult over_grpc = RunReconstruction(config, mesh, *remote).value();
  remote->Close();
  EXPECT_EQ(server->sessions().size(), 0u);  // the client deleted its session

  ASSERT_EQ(in_process.steps.size(), 4u);
  EXPECT_EQ(in_process.stop_reason, "max_views");
  ASSERT_EQ(over_grpc.steps.size(), in_process.steps.size());
  for (std::size_t i = 0; i < in_process.steps.size(); ++i) {
    // Points cross the wire as float32, so the maps may differ in a voxel or two.
    EXPECT_NEAR(over_grpc.steps[i].coverage, in_process.steps[i].coverage, 0.01) << i;
    EXPECT_TRUE(over_grpc.steps[i].sensor_pose.isApprox(in_process.steps[i].sensor_pose, 1e-6))
        << i;
    if (i > 0) {
      EXPECT_GT(in_process.steps[i].coverage, in_process.steps[i - 1].coverage) << i;
      EXPECT_GT(in_process.steps[i].score, 0) << i;
    }
  }
  EXPECT_GT(in_process.steps.back().coverage, 0.6);
}

TEST(Reconstruction, RandomViewsBaselineDrawsNewViews) {
  SimConfig config = SmallConfig();
  config.metric = "random_views";
  const sim::Mesh mesh = sim::LoadObject(config.object, config.size).value();
  std::unique_ptr<Backend> backend = MakeInProcessBackend(2);
  const SimResult result = RunReconstruction(config, mesh, *backend).value();
  ASSERT_EQ(result.steps.size(), 4u);
  for (std::size_t i = 1; i < result.steps.size(); ++i) {
    EXPECT_NEAR(result.steps[i].sensor_pose.translation().norm(), config.view_radius, 1e-6);
    EXPECT_GT(
        (result.steps[i].sensor_pose.translation() - result.steps[i - 1].sensor_pose.translation())
            .norm(),
        1e-3);
  }
}

TEST(Reconstruction, ReportsHoldTheResult) {
  const SimConfig config = SmallConfig();
  const sim::Mesh mesh = sim::LoadObject(config.object, config.size).value();
  std::unique_ptr<Backend> backend = MakeInProcessBackend(2);
  const SimResult result = RunReconstruction(config, mesh, *backend).value();
  const std::string dir = ::testing::TempDir() + "/vantage_reports";
  ASSERT_TRUE(WriteReports(dir, config, result).ok());
  ASSERT_TRUE(backend->ExportModel(dir + "/model.bt").ok());
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
  EXPECT_DOUBLE_EQ(summary["final_coverage"].get<double>(), result.steps.back().coverage);
  EXPECT_EQ(summary["coverage"].size(), 4u);
  EXPECT_EQ(summary["views"].size(), 4u);
  EXPECT_EQ(summary["configuration"]["object"], "torus");
  EXPECT_EQ(summary["timings"]["plan_ms"].size(), 4u);
  std::ifstream csv(dir + "/coverage.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 5);  // header and 4 views
  std::ifstream svg(dir + "/coverage.svg");
  const std::string plot((std::istreambuf_iterator<char>(svg)), {});
  EXPECT_NE(plot.find("<polyline"), std::string::npos);
  EXPECT_GT(std::filesystem::file_size(dir + "/model.bt"), 100u);
}

// A reconstruction goes on with the session after a server restart (--resume), and starts from a
// saved model (--prior).
TEST(Reconstruction, ResumesAfterARestartAndStartsFromAPrior) {
  SimConfig config = SmallConfig();
  config.max_views = 2;
  const sim::Mesh mesh = sim::LoadObject(config.object, config.size).value();
  const std::string dir = ::testing::TempDir() + "/vantage_resume_" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.threads = 2;
  options.state_dir = dir;
  auto server = server::VantageServer::Start(options).value();
  options.listen = "127.0.0.1:" + std::to_string(server->port());
  std::unique_ptr<Backend> first = MakeGrpcBackend(options.listen);
  const SimResult before = RunReconstruction(config, mesh, *first).value();
  const std::string id = first->SessionId();
  const std::string model = ::testing::TempDir() + "/vantage_prior_" + std::to_string(getpid());
  ASSERT_TRUE(first->ExportModel(model + ".bt").ok());
  // The server goes down and comes back on the same state directory and port.
  server.reset();
  server = server::VantageServer::Start(options).value();
  config.resume_session = id;
  std::unique_ptr<Backend> second = MakeGrpcBackend(options.listen);
  const SimResult after = RunReconstruction(config, mesh, *second).value();
  EXPECT_EQ(second->SessionId(), id);
  EXPECT_EQ(server->sessions().Get(id).value()->Read()->model().scans_integrated(), 4u);
  // The model was carried over: the resumed first view covers much more than a fresh first view.
  EXPECT_GT(after.steps.front().coverage, before.steps.front().coverage + 0.1);
  // A new run from the saved model: its first view already covers what the two views did.
  config.resume_session.clear();
  config.prior_file = model + ".bt";
  config.max_views = 1;
  std::unique_ptr<Backend> third = MakeGrpcBackend(options.listen);
  const SimResult prior = RunReconstruction(config, mesh, *third).value();
  EXPECT_GT(prior.steps.front().coverage, before.steps.front().coverage + 0.1);
  EXPECT_NE(third->SessionId(), id);
  third->Close();
  second->Close();
  first.reset();
  server.reset();
  std::filesystem::remove_all(dir);
}

TEST(Reconstruction, UnreachableServerIsAClearError) {
  std::unique_ptr<Backend> backend = MakeGrpcBackend("127.0.0.1:1");
  const Status status = backend->CreateSession({});
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("cannot reach vantage-server at 127.0.0.1:1"), std::string::npos);
}

}  // namespace
}  // namespace vantage::sim_client
