// Resource governance: every request's cost is bounded before work starts. Rays beyond the
// workspace are cut to max_ray_m; a memory budget, a session limit and a tenant's quota refuse
// work up front and change nothing; answers that could not fit the message cap are refused before
// the work, and the streams' pieces fit it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "security/auth.h"
#include "service_helpers.h"

namespace vantage::server {
namespace {

using test::SmallConfig;
using test::SphereScan;
using ::testing::HasSubstr;

class Governed {
 public:
  explicit Governed(const ServerOptions& options)
      : server_(VantageServer::Start(options).value()),
        stub_(v1::ViewPlanner::NewStub(server_->InProcessChannel())) {}

  grpc::Status Create(const v1::SessionConfig& config, std::string* id = nullptr) {
    grpc::ClientContext context;
    v1::CreateSessionRequest request;
    *request.mutable_config() = config;
    v1::Session session;
    const grpc::Status status = stub_->CreateSession(&context, request, &session);
    if (id != nullptr) *id = session.session_id();
    return status;
  }
  grpc::Status Integrate(const v1::IntegrateScanRequest& request) {
    grpc::ClientContext context;
    v1::IntegrateScanResponse response;
    return stub_->IntegrateScan(&context, request, &response);
  }
  std::string Export(const std::string& id, std::size_t* chunks = nullptr) {
    grpc::ClientContext context;
    v1::ExportModelRequest request;
    request.set_session_id(id);
    request.set_format(v1::MODEL_FORMAT_OT);
    auto reader = stub_->ExportModel(&context, request);
    v1::ModelChunk chunk;
    std::string data;
    std::size_t count = 0;
    while (reader->Read(&chunk)) {
      data += chunk.data();
      ++count;
    }
    EXPECT_TRUE(reader->Finish().ok());
    if (chunks != nullptr) *chunks = count;
    return data;
  }
  PartialModel Model(const std::string& id) {
    std::istringstream file(Export(id));
    return PartialModel::Load(file, ModelFormat::kFull, {}).value();
  }
  VantageServer& server() { return *server_; }
  v1::ViewPlanner::Stub& stub() { return *stub_; }

 private:
  std::unique_ptr<VantageServer> server_;
  std::unique_ptr<v1::ViewPlanner::Stub> stub_;
};

ServerOptions Options() {
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.threads = 2;
  return options;
}

// A scan of one point 300 m out along +x, unlimited range, updating everywhere.
v1::IntegrateScanRequest FarPoint(const std::string& id) {
  v1::IntegrateScanRequest request;
  request.set_session_id(id);
  request.set_points(wire::PointsToBytes({Vec3(300, 0, 0)}));
  request.set_frame(v1::FRAME_WORLD);
  wire::ToProto(Pose::Identity(), request.mutable_sensor_pose());
  request.set_max_range(-1);
  request.set_integration_region(v1::INTEGRATION_REGION_EVERYWHERE);
  return request;
}

TEST(Governance, RaysBeyondTheWorkspaceAreCutToMaxRay) {
  ServerOptions options = Options();
  options.max_ray_m = 2;
  Governed server(options);
  std::string id;
  ASSERT_TRUE(server.Create(SmallConfig(), &id).ok());
  ASSERT_TRUE(server.Integrate(FarPoint(id)).ok());
  const PartialModel model = server.Model(id);
  EXPECT_TRUE(model.IsMeasured(*model.KeyOf(Vec3(1.5, 0, 0))));   // cleared, within 2 m
  EXPECT_FALSE(model.IsMeasured(*model.KeyOf(Vec3(2.5, 0, 0))));  // beyond the cut
  EXPECT_FALSE(model.IsMeasured(*model.KeyOf(Vec3(300, 0, 0))));  // the end point is not marked
}

TEST(Governance, TheMemoryBudgetRefusesASessionUpFront) {
  ServerOptions options = Options();
  options.max_memory_mb = 64;
  Governed server(options);
  v1::SessionConfig big = SmallConfig();
  big.mutable_sensor()->set_width(4096);  // 4096 x 4096 rays: about 400 MB before any scan
  big.mutable_sensor()->set_height(4096);
  const grpc::Status refused = server.Create(big);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.error_message(), HasSubstr("--max-memory-mb"));
  EXPECT_EQ(server.server().sessions().size(), 0u);
  EXPECT_TRUE(server.Create(SmallConfig()).ok());
  EXPECT_LT(server.server().sessions().MemoryInUse(), std::uint64_t(1) << 20);
}

TEST(Governance,
     AWorkspacePast256CubedIsASessionWhenTheBudgetHoldsItsSnapshotAndRefusedBeforeElse) {
  // 320^3 voxels at 5 mm: a snapshot of 322^3 cells at 6 bytes, about 200 MB, made with the
  // session.
  v1::SessionConfig big = SmallConfig();
  big.mutable_model()->set_resolution(0.005);
  wire::ToProto(Box{Vec3::Constant(-0.8), Vec3::Constant(0.8)},
                big.mutable_model()->mutable_workspace());
  {
    ServerOptions options = Options();
    options.max_memory_mb = 64;
    Governed server(options);
    const grpc::Status refused = server.Create(big);
    EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
    EXPECT_THAT(refused.error_message(), HasSubstr("--max-memory-mb"));
    EXPECT_EQ(server.server().sessions().size(), 0u);
  }
  {
    // 1600^3 voxels (16 m at 1 cm): a snapshot of 24.7 GB, more than this machine holds, so a
    // session made before the check would not come back with a status. Refused up front, whether
    // created or imported.
    v1::SessionConfig huge = SmallConfig();
    huge.mutable_model()->set_resolution(0.01);
    wire::ToProto(Box{Vec3::Constant(-8), Vec3::Constant(8)},
                  huge.mutable_model()->mutable_workspace());
    ServerOptions options = Options();
    options.max_memory_mb = 1024;
    Governed server(options);
    const grpc::Status created = server.Create(huge);
    EXPECT_EQ(created.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
    EXPECT_THAT(created.error_message(), HasSubstr("--max-memory-mb"));
    PartialModelConfig model_config;
    model_config.resolution = 0.01;
    PartialModel model = PartialModel::Create(model_config).value();
    ASSERT_TRUE(model.SetProbability(*model.KeyOf(Vec3::Zero()), 0.9).ok());
    std::ostringstream file;
    ASSERT_TRUE(model.Save(file, ModelFormat::kFull).ok());
    grpc::ClientContext context;
    v1::Session imported;
    auto writer = server.stub().ImportModel(&context, &imported);
    v1::ImportModelChunk chunk;
    *chunk.mutable_config() = huge;
    chunk.set_format(v1::MODEL_FORMAT_OT);
    chunk.set_data(file.str());
    ASSERT_TRUE(writer->Write(chunk));
    writer->WritesDone();
    const grpc::Status refused = writer->Finish();
    EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
    EXPECT_THAT(refused.error_message(), HasSubstr("--max-memory-mb"));
    EXPECT_EQ(server.server().sessions().size(), 0u);
  }
  ServerOptions options = Options();
  options.max_memory_mb = 1024;
  Governed server(options);
  std::string id;
  ASSERT_TRUE(server.Create(big, &id).ok());
  EXPECT_GE(server.server().sessions().MemoryInUse(), 322ull * 322 * 322 * 6);
  ASSERT_TRUE(server.Integrate(SphereScan(id, Vec3(0.6, 0, 0.2))).ok());
  const std::shared_ptr<Session> session = server.server().sessions().Get(id).value();
  const ModelStats stats = session->Read()->model().Stats();
  EXPECT_EQ(stats.workspace_voxels, 320ull * 320 * 320);
  EXPECT_GT(stats.occupied, 100u);
}

TEST(Governance, AScanThatCouldPassTheSessionLimitChangesNothing) {
  ServerOptions options = Options();
  options.max_session_mb = 1;
  Governed server(options);
  std::string id;
  ASSERT_TRUE(server.Create(SmallConfig(), &id).ok());
  ASSERT_TRUE(server.Integrate(SphereScan(id, Vec3(1, 0, 0.3))).ok());  // clipped: small
  const std::string before = server.Export(id);
  // 20 m rays everywhere at 2 cm: more than 1 MiB could be added.
  v1::IntegrateScanRequest far = FarPoint(id);
  std::vector<Vec3> points;
  for (int i = 0; i < 200; ++i) points.push_back(Vec3(300, 0.5 * i, 0));
  far.set_points(wire::PointsToBytes(points));
  const grpc::Status refused = server.Integrate(far);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.error_message(), HasSubstr("--max-session-mb"));
  EXPECT_EQ(server.Export(id), before);
}

// The bound is an upper bound: what a scan adds stays below what was reserved for it.
TEST(Governance, TheGrowthBoundHoldsForRealScans) {
  PartialModelConfig config;
  config.resolution = 0.02;
  for (const IntegrationRegion region :
       {IntegrationRegion::kWorkspace, IntegrationRegion::kEverywhere}) {
    config.integration_region = region;
    PartialModel model = PartialModel::Create(config).value();
    for (int i = 0; i < 4; ++i) {
      const double angle = 1.3 * i;
      const Vec3 eye(std::cos(angle), std::sin(angle), 0.3);
      const Sensor sensor(SensorConfig{64, 48, 58, 45, 0.1, 3.0});
      const Pose pose = LookAt(eye, Vec3::Zero());
      const std::vector<Vec3> points =
          vantage::test::ScanSphere(sensor, pose, Vec3::Zero(), 0.15).points;
      std::vector<Vec3> misses;
      for (const Vec3& ray : sensor.rays()) misses.push_back(pose.linear() * ray);
      misses.resize(misses.size() / 2);
      const std::size_t before = model.MemoryBytes();
      const std::uint64_t bound =
          model.GrowthBoundBytes(points, misses, eye, 3.0, std::nullopt, before);
      ASSERT_TRUE(model.Integrate(points, misses, eye, 3.0).ok());
      EXPECT_LE(model.MemoryBytes() - before, bound) << "scan " << i;
    }
  }
}

TEST(Governance, ATenantsMemoryQuotaIsItsOwn) {
  const std::string path = ::testing::TempDir() + "/vantage_quota_auth.yaml";
  std::ofstream(path) << "tenants:\n  - name: small\n    token_sha256: "
                      << test::TokenSha256Hex("t") << "\n    max_memory_mb: 4\n";
  ServerOptions options = Options();
  options.auth_file = path;
  Governed server(options);
  v1::SessionConfig wide = SmallConfig();
  wide.mutable_sensor()->set_width(512);  // 512 x 512 rays: 6.3 MB
  wide.mutable_sensor()->set_height(512);
  grpc::ClientContext context;
  context.AddMetadata("authorization", "Bearer t");
  v1::CreateSessionRequest request;
  *request.mutable_config() = wide;
  v1::Session session;
  const grpc::Status refused = server.stub().CreateSession(&context, request, &session);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.error_message(), HasSubstr("tenant small"));
}

TEST(Governance, AnswersFitTheMessageCap) {
  ServerOptions options = Options();
  options.max_message_mb = 1;
  Governed server(options);
  std::string id;
  v1::SessionConfig config = SmallConfig();
  config.mutable_model()->set_resolution(0.005);  // a model of more than a MiB
  ASSERT_TRUE(server.Create(config, &id).ok());
  for (const Vec3& eye : {Vec3(1, 0, 0.3), Vec3(-1, 0, 0.3), Vec3(0, 1, -0.3), Vec3(0, -1, 0.6)}) {
    ASSERT_TRUE(server.Integrate(SphereScan(id, eye, 320, 240)).ok());
  }
  // Refused before any work: 10000 views do not fit in 1 MiB.
  {
    grpc::ClientContext context;
    v1::PlanViewsRequest request;
    request.set_session_id(id);
    request.set_top_k(10000);
    v1::PlanViewsResponse response;
    const grpc::Status status = server.stub().PlanViews(&context, request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
    EXPECT_THAT(status.error_message(), HasSubstr("top_k"));
  }
  {
    grpc::ClientContext context;
    v1::GetVoxelsRequest request;
    request.set_session_id(id);
    request.set_batch_size(1000000);
    auto reader = server.stub().GetVoxels(&context, request);
    v1::VoxelBatch batch;
    EXPECT_FALSE(reader->Read(&batch));
    const grpc::Status status = reader->Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
    EXPECT_THAT(status.error_message(), HasSubstr("batch_size"));
  }
  // The streams' pieces fit: every unknown voxel at the default batch, the model in chunks.
  {
    grpc::ClientContext context;
    v1::GetVoxelsRequest request;
    request.set_session_id(id);
    request.add_classes(v1::VOXEL_CLASS_UNKNOWN);
    auto reader = server.stub().GetVoxels(&context, request);
    v1::VoxelBatch batch;
    std::size_t batches = 0;
    while (reader->Read(&batch)) ++batches;
    EXPECT_TRUE(reader->Finish().ok());
    EXPECT_GT(batches, 1u);
  }
  // A model of more than a MiB (no two neighbours alike, so nothing prunes) goes in and comes out
  // in chunks that fit.
  PartialModelConfig model_config;
  model_config.resolution = 0.01;
  PartialModel model = PartialModel::Create(model_config).value();
  const KeyBox& box = model.workspace_keys();
  for (int x = box.min[0]; x < box.min[0] + 70; ++x) {
    for (int y = box.min[1]; y < box.min[1] + 70; ++y) {
      for (int z = box.min[2]; z < box.min[2] + 70; ++z) {
        const VoxelKey key{std::uint16_t(x), std::uint16_t(y), std::uint16_t(z)};
        ASSERT_TRUE(model.SetProbability(key, (x + y + z) % 2 ? 0.3 : 0.8).ok());
      }
    }
  }
  std::ostringstream file;
  ASSERT_TRUE(model.Save(file, ModelFormat::kFull).ok());
  ASSERT_GT(file.str().size(), std::size_t(1) << 20);
  grpc::ClientContext context;
  v1::Session imported;
  auto writer = server.stub().ImportModel(&context, &imported);
  for (std::size_t offset = 0; offset < file.str().size(); offset += 256 << 10) {
    v1::ImportModelChunk chunk;
    if (offset == 0) {
      *chunk.mutable_config() = SmallConfig();
      chunk.set_format(v1::MODEL_FORMAT_OT);
    }
    chunk.set_data(file.str().substr(offset, 256 << 10));
    ASSERT_TRUE(writer->Write(chunk));
  }
  writer->WritesDone();
  ASSERT_TRUE(writer->Finish().ok());
  std::size_t chunks = 0;
  EXPECT_EQ(server.Export(imported.session_id(), &chunks), file.str());
  EXPECT_GT(chunks, 1u);
}

// The largest sensor (4096 x 4096 rays, seconds a view): a plan past its deadline lets go of the
// session soon, so a scan that waits for it gets in. Within 100 ms on an idle machine; the bound
// here is a second, which a view traced or scored to its end would pass, and which holds when
// other work shares the cores (scripts/test --busy).
TEST(Governance, APlanStopsSoonAfterItsDeadline) {
  ServerOptions options = Options();
  options.max_plan_rays = 0;  // no cap: the deadline has to stop it
  Governed server(options);
  v1::SessionConfig config = SmallConfig();
  config.mutable_sensor()->set_width(4096);
  config.mutable_sensor()->set_height(4096);
  std::string id;
  ASSERT_TRUE(server.Create(config, &id).ok());
  ASSERT_TRUE(server.Integrate(SphereScan(id, Vec3(1, 0, 0.3))).ok());
  const auto integrate_ms = [&](const Vec3& eye) {
    const auto start = std::chrono::steady_clock::now();
    EXPECT_TRUE(server.Integrate(SphereScan(id, eye)).ok());
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
  };
  const double alone_ms = integrate_ms(Vec3(0, 1, 0.3));
  grpc::ClientContext context;
  const auto deadline = std::chrono::system_clock::now() + std::chrono::milliseconds(1500);
  context.set_deadline(deadline);
  v1::PlanViewsRequest request;
  request.set_session_id(id);
  (*request.mutable_synthesis()->mutable_params())["count"] = "16";
  request.set_ray_stride(1);  // every one of the 16 M rays: the deadline has to stop it
  v1::PlanViewsResponse response;
  std::thread scan([&] {
    std::this_thread::sleep_until(deadline - std::chrono::milliseconds(500));
    const double waited_ms = integrate_ms(Vec3(0, -1, 0.3));  // waits for the plan to let go
    const double past_deadline_ms =
        std::chrono::duration<double, std::milli>(std::chrono::system_clock::now() - deadline)
            .count();
    EXPECT_LT(past_deadline_ms - alone_ms, 1000.0) << "waited " << waited_ms << " ms";
  });
  const grpc::Status status = server.stub().PlanViews(&context, request, &response);
  scan.join();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
}

TEST(Governance, APlanPastTheRayCapIsRefusedBeforeAnyTrace) {
  ServerOptions options = Options();
  options.max_plan_rays = 100000;
  Governed server(options);
  std::string id;
  ASSERT_TRUE(server.Create(SmallConfig(), &id).ok());  // 32 x 24 = 768 rays
  ASSERT_TRUE(server.Integrate(SphereScan(id, Vec3(1, 0, 0.3))).ok());
  grpc::ClientContext context;
  v1::PlanViewsRequest request;
  request.set_session_id(id);
  (*request.mutable_synthesis()->mutable_params())["count"] = "400";  // 307200 rays
  v1::PlanViewsResponse response;
  const grpc::Status status = server.stub().PlanViews(&context, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(status.error_message(), HasSubstr("more than the cap of 100000"));
  grpc::ClientContext list_context;
  v1::ListMethodsResponse methods;
  ASSERT_TRUE(server.stub().ListMethods(&list_context, {}, &methods).ok());
  EXPECT_EQ(methods.max_plan_rays(), 100000u);
  (*request.mutable_synthesis()->mutable_params())["count"] = "100";  // 76800 rays
  grpc::ClientContext again;
  EXPECT_TRUE(server.stub().PlanViews(&again, request, &response).ok());
  // Two passes count the rays they trace: the 400 on 16 x 12 rays and the best 16 on 768 (89088).
  (*request.mutable_synthesis()->mutable_params())["count"] = "400";
  request.set_coarse_stride(2);
  grpc::ClientContext two_passes;
  EXPECT_TRUE(server.stub().PlanViews(&two_passes, request, &response).ok());
  EXPECT_EQ(response.coarse_stride(), 2u);
  EXPECT_EQ(response.shortlisted(), 16u);
  (*request.mutable_synthesis()->mutable_params())["count"] = "1000";  // 204288 rays
  grpc::ClientContext too_many;
  const grpc::Status refused = server.stub().PlanViews(&too_many, request, &response);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.error_message(),
              HasSubstr("x 192 rays (the coarse pass) + 16 x 768 rays = "));
}

}  // namespace
}  // namespace vantage::server

namespace vantage::server {
namespace {

// A figure of /proc/<pid>/status ("VmRSS", "VmHWM": the resident and the peak resident memory), in
// bytes.
std::uint64_t ProcStatusBytes(pid_t pid, const std::string& field) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind(field + ":", 0) == 0) return std::stoull(line.substr(field.size() + 1)) << 10;
  }
  ADD_FAILURE() << "no " << field << " for " << pid;
  return 0;
}

// A session with a 1024 x 768 sensor (786 432 rays) scanned once, on the real binary.
struct BigSensorPlan {
  explicit BigSensorPlan(const std::string& budget_mb)
      : server({"--listen", "127.0.0.1:0", "--threads", "2", "--max-memory-mb", budget_mb}) {
    stub = server.Stub();
    v1::CreateSessionRequest create;
    *create.mutable_config() = test::SmallConfig();
    create.mutable_config()->mutable_sensor()->set_width(1024);
    create.mutable_config()->mutable_sensor()->set_height(768);
    grpc::ClientContext context;
    const grpc::Status created = stub->CreateSession(&context, create, &session);
    EXPECT_TRUE(created.ok()) << created.error_message();
    grpc::ClientContext scan_context;
    v1::IntegrateScanResponse scanned;
    EXPECT_TRUE(stub->IntegrateScan(&scan_context,
                                    test::SphereScan(session.session_id(), Vec3(1, 0, 0.3)),
                                    &scanned)
                    .ok());
  }
  // The plan's status and response, and how far the server's peak memory rose above its memory
  // before it.
  grpc::Status Plan(v1::PlanViewsResponse* response, std::uint64_t* peak_rise) {
    const std::uint64_t before = ProcStatusBytes(server.pid(), "VmRSS");
    grpc::ClientContext context;
    v1::PlanViewsRequest request;
    request.set_session_id(session.session_id());
    (*request.mutable_synthesis()->mutable_params())["count"] = "4";
    request.set_ray_stride(1);  // every ray: the point is the buffers of a large sensor's view
    const grpc::Status status = stub->PlanViews(&context, request, response);
    const std::uint64_t peak = ProcStatusBytes(server.pid(), "VmHWM");
    *peak_rise = peak > before ? peak - before : 0;
    return status;
  }

  test::ServerProcess server;
  std::unique_ptr<v1::ViewPlanner::Stub> stub;
  v1::Session session;
};

TEST(Governance, ABigSensorsPlanHoldsAChunkOfRaysAtATimeAndFitsATightBudget) {
  // 786 432 rays. A whole view's trace held at once took 75 MB of per-ray buffers for the 2 threads
  // and at least 24 MB of traces each, and a 100 MB budget refused the plan; a chunk of 2 048 rays
  // needs well under 1 MB a thread, and the plan is the same.
  std::uint64_t roomy_rise = 0, tight_rise = 0;
  v1::PlanViewsResponse roomy_plan, tight_plan;
  {
    BigSensorPlan roomy("8000");
    const grpc::Status status = roomy.Plan(&roomy_plan, &roomy_rise);
    ASSERT_TRUE(status.ok()) << status.error_message();
  }
  BigSensorPlan tight("100");
  const grpc::Status status = tight.Plan(&tight_plan, &tight_rise);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(tight_plan.views_size(), roomy_plan.views_size());
  ASSERT_GT(tight_plan.views_size(), 0);
  for (int i = 0; i < tight_plan.views_size(); ++i) {
    EXPECT_EQ(tight_plan.views(i).score(), roomy_plan.views(i).score()) << i;
    EXPECT_EQ(tight_plan.views(i).candidate_index(), roomy_plan.views(i).candidate_index()) << i;
  }
  EXPECT_GT(tight_plan.views(0).score(), 0);
  // Neither plan's peak rose by what one view's whole trace took.
  EXPECT_LT(roomy_rise, std::uint64_t(32) << 20);
  EXPECT_LT(tight_rise, std::uint64_t(32) << 20);
  EXPECT_EQ(tight.server.StopWith(SIGTERM), 0);
}

}  // namespace
}  // namespace vantage::server
