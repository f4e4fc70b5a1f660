// Handler tests over an in-process channel: the calls, their answers and the bad input they
// refuse (the limits, deadlines and concurrency are in service_limits_test.cc).
#include <atomic>
#include <map>
#include <sstream>
#include <thread>

#include "service_fixture.h"

namespace vantage::server {
namespace {

using test::SmallConfig;
using test::SphereScan;
using ::testing::HasSubstr;

TEST_F(ServiceTest, SessionLifecycle) {
  const std::string id = Create(v1::SessionConfig());
  EXPECT_EQ(id.size(), 32u);
  const v1::Session session = Get(id);
  EXPECT_EQ(session.session_id(), id);
  // Defaults are filled in.
  EXPECT_DOUBLE_EQ(session.config().model().resolution(), 0.01);
  EXPECT_DOUBLE_EQ(session.config().model().workspace().max().x(), 0.3);
  EXPECT_EQ(session.config().sensor().width(), 160);
  EXPECT_DOUBLE_EQ(session.config().sensor().max_depth(), 3.0);
  EXPECT_DOUBLE_EQ(session.config().robot().sensor_mount().orientation().w(), 0.5);
  EXPECT_EQ(session.stats().workspace_voxels(), 60u * 60u * 60u);
  EXPECT_EQ(session.stats().unknown(), 60u * 60u * 60u);
  EXPECT_GT(session.created_unix_ms(), 0);

  const std::string other = Create();
  grpc::ClientContext list_context;
  v1::ListSessionsResponse list;
  ASSERT_TRUE(stub_->ListSessions(&list_context, {}, &list).ok());
  ASSERT_EQ(list.sessions_size(), 2);

  grpc::ClientContext delete_context;
  v1::DeleteSessionRequest del;
  del.set_session_id(id);
  v1::DeleteSessionResponse deleted;
  ASSERT_TRUE(stub_->DeleteSession(&delete_context, del, &deleted).ok());
  grpc::ClientContext get_context;
  v1::GetSessionRequest get;
  get.set_session_id(id);
  v1::Session gone;
  ExpectStatus(stub_->GetSession(&get_context, get, &gone), grpc::StatusCode::NOT_FOUND, id);
  EXPECT_EQ(Get(other).session_id(), other);
}

TEST_F(ServiceTest, IntegrateThenPlanTowardTheUnseenSide) {
  const std::string id = Create();
  v1::IntegrateScanResponse integrated;
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(1, 0, 0)), &integrated).ok());
  EXPECT_GT(integrated.points(), 30u);
  EXPECT_GT(integrated.stats().occupied(), 50u);
  EXPECT_EQ(integrated.stats().scans(), 1u);

  v1::PlanViewsRequest request = PlanRequest(id);
  request.set_top_k(5);
  v1::PlanViewsResponse response;
  ASSERT_TRUE(Plan(request, &response).ok());
  ASSERT_EQ(response.views_size(), 5);
  EXPECT_EQ(response.candidates(), 16u);
  EXPECT_EQ(response.feasible(), 16u);
  for (int i = 1; i < response.views_size(); ++i) {
    EXPECT_GE(response.views(i - 1).utility(), response.views(i).utility());
  }
  const v1::ScoredView& best = response.views(0);
  EXPECT_LT(best.sensor_pose().position().x(), 0);
  EXPECT_GT(best.score(), 0);
  EXPECT_TRUE(best.feasible());
  EXPECT_EQ(best.stats().rays(), 32u * 24u);
  EXPECT_EQ(response.ray_stride(), 1u);  // a small sensor is traced whole
  EXPECT_EQ(response.rays_per_view(), 32u * 24u);
  EXPECT_EQ(response.coarse_stride(), 1u);  // 16 candidates: no more than a shortlist
  EXPECT_EQ(response.shortlisted(), 16u);
  // The robot pose and the sensor pose agree through the mount.
  Pose sensor, body;
  ASSERT_TRUE(FromProto(best.sensor_pose(), "s", &sensor).ok());
  ASSERT_TRUE(FromProto(best.robot_pose(), "r", &body).ok());
  EXPECT_TRUE((body * FreeFlyerConfig::DefaultSensorMount()).isApprox(sensor, 1e-9));
  EXPECT_FALSE(response.stop().stop());
  EXPECT_EQ(response.stop().reason(), v1::STOP_REASON_NONE);
  EXPECT_GT(response.timings().total_ms(), 0);
  EXPECT_GT(response.voxel_visits(), 0u);
  // Two passes: the 16 ranked on every second ray, the best 6 traced whole.
  const std::uint32_t best_candidate = best.candidate_index();
  request.set_coarse_stride(2);
  request.set_shortlist(6);
  ASSERT_TRUE(Plan(request, &response).ok());
  EXPECT_EQ(response.coarse_stride(), 2u);
  EXPECT_EQ(response.shortlisted(), 6u);
  ASSERT_EQ(response.views_size(), 5);
  EXPECT_EQ(response.views(0).candidate_index(), best_candidate);
  EXPECT_EQ(response.views(0).stats().rays(), 32u * 24u);
}

TEST_F(ServiceTest, StopSuggestions) {
  const std::string id = Create();
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(1, 0, 0))).ok());
  v1::PlanViewsRequest request = PlanRequest(id);
  request.mutable_stop_criteria()->set_max_scans(1);
  v1::PlanViewsResponse response;
  ASSERT_TRUE(Plan(request, &response).ok());
  EXPECT_TRUE(response.stop().stop());
  EXPECT_EQ(response.stop().reason(), v1::STOP_REASON_MAX_SCANS);
  request = PlanRequest(id);
  request.mutable_stop_criteria()->set_min_information(1e12);
  ASSERT_TRUE(Plan(request, &response).ok());
  EXPECT_EQ(response.stop().reason(), v1::STOP_REASON_LOW_INFORMATION);
  request = PlanRequest(id);
  (*request.mutable_synthesis()->mutable_params())["radius"] = "0.05";  // inside the unknown
  ASSERT_TRUE(Plan(request, &response).ok());
  EXPECT_EQ(response.views_size(), 0);
  EXPECT_EQ(response.stop().reason(), v1::STOP_REASON_NO_FEASIBLE_CANDIDATE);
}

TEST_F(ServiceTest, WorldFrameAndRobotPoseGiveTheSameModel) {
  const std::string by_sensor = Create();
  const std::string by_robot = Create();
  v1::IntegrateScanRequest sensor_frame = SphereScan(by_sensor, Vec3(0.8, 0.5, 0.3));
  ASSERT_TRUE(Integrate(sensor_frame).ok());
  // The same scan in the world frame, located by the robot pose.
  Pose pose;
  ASSERT_TRUE(FromProto(sensor_frame.sensor_pose(), "p", &pose).ok());
  std::vector<Vec3> points;
  ASSERT_TRUE(PointsFromBytes(sensor_frame.points(), "points", 1 << 20, &points).ok());
  for (Vec3& point : points) point = pose * point;
  v1::IntegrateScanRequest world = sensor_frame;
  world.set_session_id(by_robot);
  world.set_frame(v1::FRAME_WORLD);
  world.set_points(PointsToBytes(points));
  ToProto(pose * FreeFlyerConfig::DefaultSensorMount().inverse(), world.mutable_robot_pose());
  ASSERT_TRUE(Integrate(world).ok());
  const v1::ModelStats a = Get(by_sensor).stats();
  const v1::ModelStats b = Get(by_robot).stats();
  EXPECT_GT(a.occupied(), 0u);
  EXPECT_NEAR(double(a.occupied()), double(b.occupied()), 2);  // float rounding of the points
  EXPECT_NEAR(double(a.free()), double(b.free()), 0.01 * double(a.free()));
}

TEST_F(ServiceTest, EvaluateViewsScoresInTheGivenOrder) {
  const std::string id = Create();
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(1, 0, 0))).ok());
  v1::EvaluateViewsRequest request;
  request.set_session_id(id);
  request.mutable_metric()->set_name("sig");
  ToProto(LookAt(Vec3(-1, 0, 0), Vec3::Zero()), request.add_sensor_poses());
  ToProto(LookAt(Vec3(1, 0, 0), Vec3(3, 0, 0)), request.add_sensor_poses());     // looks away
  ToProto(LookAt(Vec3(0.01, 0, 0), Vec3(1, 0, 0)), request.add_sensor_poses());  // inside
  grpc::ClientContext context;
  v1::EvaluateViewsResponse response;
  ASSERT_TRUE(stub_->EvaluateViews(&context, request, &response).ok());
  ASSERT_EQ(response.views_size(), 3);
  EXPECT_GT(response.views(0).score(), 0);
  EXPECT_EQ(response.views(1).score(), 0);
  EXPECT_TRUE(response.views(0).feasible());
  EXPECT_FALSE(response.views(2).feasible());
  EXPECT_EQ(response.views(2).candidate_index(), 2u);
}

TEST_F(ServiceTest, ListMethodsDescribesEveryStrategy) {
  grpc::ClientContext context;
  v1::ListMethodsResponse response;
  ASSERT_TRUE(stub_->ListMethods(&context, {}, &response).ok());
  EXPECT_EQ(std::size_t(response.metrics_size()), RegisteredMetrics().size());
  EXPECT_EQ(std::size_t(response.synthesis_methods_size()), RegisteredSynthesisMethods().size());
  bool found = false;
  for (const v1::MethodInfo& method : response.synthesis_methods()) {
    if (method.name() != "view_sphere") continue;
    for (const v1::ParameterInfo& parameter : method.parameters()) {
      if (parameter.name() != "radius") continue;
      found = true;
      EXPECT_EQ(parameter.type(), v1::PARAMETER_TYPE_DOUBLE);
      EXPECT_EQ(parameter.default_value(), "0");
      EXPECT_GT(parameter.max(), parameter.min());
      EXPECT_FALSE(parameter.description().empty());
    }
  }
  EXPECT_TRUE(found);
}

std::string Export(v1::ViewPlanner::Stub& stub, const std::string& id, v1::ModelFormat format,
                   grpc::Status* status) {
  grpc::ClientContext context;
  v1::ExportModelRequest request;
  request.set_session_id(id);
  request.set_format(format);
  auto reader = stub.ExportModel(&context, request);
  v1::ModelChunk chunk;
  std::string data;
  while (reader->Read(&chunk)) {
    EXPECT_EQ(chunk.offset(), data.size());
    data += chunk.data();
    EXPECT_LE(data.size(), chunk.total_size());
  }
  *status = reader->Finish();
  return data;
}

TEST_F(ServiceTest, ExportModelStreamsAFileOctoMapReads) {
  const std::string id = Create();
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(1, 0, 0))).ok());
  const v1::ModelStats stats = Get(id).stats();
  for (const v1::ModelFormat format : {v1::MODEL_FORMAT_BT, v1::MODEL_FORMAT_OT}) {
    grpc::Status status;
    const std::string data = Export(*stub_, id, format, &status);
    ASSERT_TRUE(status.ok()) << status.error_message();
    std::istringstream file(data);
    PartialModelConfig config;
    config.resolution = 0.02;
    const PartialModel loaded =
        PartialModel::Load(
            file, format == v1::MODEL_FORMAT_BT ? ModelFormat::kBinary : ModelFormat::kFull, config)
            .value();
    EXPECT_EQ(loaded.Stats().occupied, stats.occupied());
    EXPECT_EQ(loaded.Stats().free, stats.free());
  }
  grpc::Status status;
  Export(*stub_, "nope", v1::MODEL_FORMAT_BT, &status);
  ExpectStatus(status, grpc::StatusCode::NOT_FOUND, "session_id");
}

struct VoxelDump {
  std::size_t voxels = 0;
  int batches = 0;
  std::vector<Vec3> centres;
};

VoxelDump ReadVoxels(v1::ViewPlanner::Stub& stub, const v1::GetVoxelsRequest& request,
                     grpc::Status* status) {
  grpc::ClientContext context;
  auto reader = stub.GetVoxels(&context, request);
  v1::VoxelBatch batch;
  VoxelDump dump;
  while (reader->Read(&batch)) {
    ++dump.batches;
    std::vector<Vec3> centres;
    EXPECT_TRUE(PointsFromBytes(batch.centers(), "centers", 1 << 24, &centres).ok());
    EXPECT_EQ(int(centres.size()), batch.classes_size());
    EXPECT_EQ(int(centres.size()), batch.probabilities_size());
    dump.voxels += centres.size();
    dump.centres.insert(dump.centres.end(), centres.begin(), centres.end());
  }
  *status = reader->Finish();
  return dump;
}

TEST_F(ServiceTest, GetVoxelsFiltersByClassAndBox) {
  const std::string id = Create();
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(1, 0, 0))).ok());
  const v1::ModelStats stats = Get(id).stats();
  v1::GetVoxelsRequest request;
  request.set_session_id(id);
  grpc::Status status;
  VoxelDump occupied = ReadVoxels(*stub_, request, &status);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(occupied.voxels, stats.occupied());
  for (const Vec3& centre : occupied.centres) EXPECT_GT(centre.x(), 0.0);  // the seen side
  request.set_batch_size(10);
  EXPECT_EQ(ReadVoxels(*stub_, request, &status).batches, int((stats.occupied() + 9) / 10));
  request.clear_batch_size();
  request.add_classes(v1::VOXEL_CLASS_FRONTIER_UNKNOWN);
  request.add_classes(v1::VOXEL_CLASS_FREE);
  request.add_classes(v1::VOXEL_CLASS_OCCUPIED);
  EXPECT_EQ(ReadVoxels(*stub_, request, &status).voxels,
            stats.frontier_unknown() + stats.free() + stats.occupied());
  request.clear_classes();
  ToProto(Vec3(0.1, -1, -1), request.mutable_box()->mutable_min());
  ToProto(Vec3(1, 1, 1), request.mutable_box()->mutable_max());
  const VoxelDump boxed = ReadVoxels(*stub_, request, &status);
  EXPECT_LT(boxed.voxels, stats.occupied());
  for (const Vec3& centre : boxed.centres) EXPECT_GE(centre.x(), 0.1);
}

// Every kind of bad input: the status code, the field named, and the session untouched.
TEST_F(ServiceTest, BadScansAreRejectedAndLeaveTheSessionAsItWas) {
  const std::string id = Create();
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(1, 0, 0))).ok());
  const v1::ModelStats before = Get(id).stats();
  const v1::IntegrateScanRequest good = SphereScan(id, Vec3(0, 1, 0));
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();

  v1::IntegrateScanRequest bad = good;
  bad.set_points(PointsToBytes({Vec3(0, 0, 1), Vec3(nan, 0, 1)}));
  ExpectStatus(Integrate(bad), grpc::StatusCode::INVALID_ARGUMENT, "points[1]");
  bad.set_points(PointsToBytes({Vec3(0, inf, 1)}));
  ExpectStatus(Integrate(bad), grpc::StatusCode::INVALID_ARGUMENT, "points[0]");
  bad = good;
  bad.set_points(good.points().substr(0, 13));
  ExpectStatus(Integrate(bad), grpc::StatusCode::INVALID_ARGUMENT, "multiple of 12");
  bad.set_points("");
  ExpectStatus(Integrate(bad), grpc::StatusCode::INVALID_ARGUMENT,
               "points and miss_directions are both empty");
  bad = good;
  bad.mutable_sensor_pose()->mutable_orientation()->set_w(0);
  bad.mutable_sensor_pose()->mutable_orientation()->set_x(0);
  bad.mutable_sensor_pose()->mutable_orientation()->set_y(0);
  bad.mutable_sensor_pose()->mutable_orientation()->set_z(0);
  ExpectStatus(Integrate(bad), grpc::StatusCode::INVALID_ARGUMENT,
               "sensor_pose.orientation must be a unit quaternion");
  bad = good;
  bad.mutable_sensor_pose()->mutable_orientation()->set_w(2);
  ExpectStatus(Integrate(bad), grpc::StatusCode::INVALID_ARGUMENT, "sensor_pose.orientation");
  bad = good;
  bad.mutable_sensor_pose()->mutable_position()->set_y(nan);
  ExpectStatus(Integrate(bad), grpc::StatusCode::INVALID_ARGUMENT, "sensor_pose.position");
  bad = good;
  bad.clear_sensor_pose();
  ExpectStatus(Integrate(bad), grpc::StatusCode::INVALID_ARGUMENT, "sensor_pose or robot_pose");
  bad = good;
  bad.set_frame(v1::FRAME_UNSPECIFIED);
  ExpectStatus(Integrate(bad), grpc::StatusCode::INVALID_ARGUMENT, "frame");
  bad = good;
  bad.set_max_range(nan);
  ExpectStatus(Integrate(bad), grpc::StatusCode::INVALID_ARGUMENT, "max_range");
  bad = good;
  bad.set_session_id("0123");
  ExpectStatus(Integrate(bad), grpc::StatusCode::NOT_FOUND, "session_id '0123'");
  bad = good;
  bad.set_points(PointsToBytes(std::vector<Vec3>(5'000'001, Vec3(0, 0, 1))));
  ExpectStatus(Integrate(bad), grpc::StatusCode::RESOURCE_EXHAUSTED, "points");
  // Misses: unit directions, counted with the points against the limit, and a finite range.
  bad = good;
  bad.set_miss_directions(PointsToBytes({Vec3(0, 0, 1), Vec3(0, 0, 2)}));
  ExpectStatus(Integrate(bad), grpc::StatusCode::INVALID_ARGUMENT, "miss_directions[1]");
  bad.set_miss_directions(PointsToBytes({Vec3(0, 0, 1)}).substr(0, 7));
  ExpectStatus(Integrate(bad), grpc::StatusCode::INVALID_ARGUMENT, "miss_directions holds 7 bytes");
  bad.set_miss_directions(PointsToBytes({Vec3(0, 0, 1)}));
  bad.set_max_range(-1);
  ExpectStatus(Integrate(bad), grpc::StatusCode::INVALID_ARGUMENT, "max_range");
  bad = good;
  bad.set_points(PointsToBytes(std::vector<Vec3>(4'000'000, Vec3(0, 0, 1))));
  bad.set_miss_directions(PointsToBytes(std::vector<Vec3>(1'000'001, Vec3(0, 0, 1))));
  ExpectStatus(Integrate(bad), grpc::StatusCode::RESOURCE_EXHAUSTED, "miss_directions");
  bad = good;
  bad.set_integration_region(v1::IntegrationRegion(7));
  ExpectStatus(Integrate(bad), grpc::StatusCode::INVALID_ARGUMENT, "integration_region 7");

  const v1::ModelStats after = Get(id).stats();
  EXPECT_EQ(after.SerializeAsString(), before.SerializeAsString());
  EXPECT_TRUE(Integrate(good).ok());  // and the session still works
}

// Rays without a return clear free space in the workspace, and only there unless the scan asks for
// the whole OctoMap.
TEST_F(ServiceTest, MissesClearTheWorkspaceAndTheRegionIsChosenPerScan) {
  const std::string clipped = Create();
  const std::string everywhere = Create();
  v1::IntegrateScanRequest request = SphereScan(clipped, Vec3(1, 0, 0));
  request.clear_points();
  std::vector<Vec3> misses;
  for (const double y : {-0.1, 0.0, 0.1}) misses.push_back(Vec3(0, y, 1).normalized());
  request.set_miss_directions(PointsToBytes(misses));
  v1::IntegrateScanResponse response;
  ASSERT_TRUE(Integrate(request, &response).ok());
  EXPECT_EQ(response.misses(), 3u);
  EXPECT_EQ(response.points(), 0u);
  EXPECT_TRUE(response.clipped());
  EXPECT_GT(response.stats().free(), 40u);  // 2 cm voxels across a 0.6 m box, three rays
  request.set_session_id(everywhere);
  request.set_integration_region(v1::INTEGRATION_REGION_EVERYWHERE);
  ASSERT_TRUE(Integrate(request, &response).ok());
  EXPECT_FALSE(response.clipped());
  // The same voxels in the workspace; the whole OctoMap holds the rays' far parts too.
  const v1::Session a = Get(clipped), b = Get(everywhere);
  EXPECT_EQ(a.stats().free(), b.stats().free());
  EXPECT_GT(b.stats().tree_nodes(), a.stats().tree_nodes());
  EXPECT_EQ(a.config().model().integration_region(), v1::INTEGRATION_REGION_WORKSPACE);
}

TEST_F(ServiceTest, AClientMayChooseTheSessionId) {
  const std::string id = NewSessionId();
  v1::CreateSessionRequest request;
  request.set_session_id(id);
  v1::Session session;
  grpc::ClientContext first;
  ASSERT_TRUE(stub_->CreateSession(&first, request, &session).ok());
  EXPECT_EQ(session.session_id(), id);
  grpc::ClientContext again;
  ExpectStatus(stub_->CreateSession(&again, request, &session), grpc::StatusCode::ALREADY_EXISTS,
               id);
  request.set_session_id("not-an-id");
  grpc::ClientContext bad;
  ExpectStatus(stub_->CreateSession(&bad, request, &session), grpc::StatusCode::INVALID_ARGUMENT,
               "session_id");
}

TEST_F(ServiceTest, BadSessionConfigsNameTheField) {
  const auto expect_invalid = [&](const v1::SessionConfig& config, const std::string& field) {
    grpc::ClientContext context;
    v1::CreateSessionRequest request;
    *request.mutable_config() = config;
    v1::Session session;
    ExpectStatus(stub_->CreateSession(&context, request, &session),
                 grpc::StatusCode::INVALID_ARGUMENT, field);
  };
  v1::SessionConfig config;
  config.mutable_model()->set_resolution(0);
  expect_invalid(config, "model.resolution");
  config.mutable_model()->set_resolution(-0.01);
  expect_invalid(config, "model.resolution");
  config = {};
  config.mutable_model()->mutable_workspace()->mutable_min()->set_x(1);
  expect_invalid(config, "model.workspace");
  config = {};
  config.mutable_sensor()->set_width(0);
  expect_invalid(config, "sensor.width");
  config = {};
  config.mutable_sensor()->set_max_depth(std::nan(""));
  expect_invalid(config, "sensor.max_depth");
  config = {};
  config.mutable_robot()->mutable_sensor_mount()->mutable_orientation()->set_w(3);
  expect_invalid(config, "robot.sensor_mount.orientation");
  grpc::ClientContext context;
  v1::ListSessionsResponse list;
  ASSERT_TRUE(stub_->ListSessions(&context, {}, &list).ok());
  EXPECT_EQ(list.sessions_size(), 0);
}

TEST_F(ServiceTest, AScanThatReachesNoWorkspaceVoxelIsSaidSoAndSoIsThePlan) {
  const std::string id = Create();  // the default workspace: a 0.64 m cube at the origin
  // The sphere seen from 1 m, but the points given 10 m away (a unit mistake, say).
  v1::IntegrateScanRequest scan = SphereScan(id, Vec3(1, 0, 0));
  std::vector<Vec3> points;
  ASSERT_TRUE(PointsFromBytes(scan.points(), "points", 1 << 20, &points).ok());
  for (Vec3& point : points) point *= 10;
  scan.set_points(PointsToBytes(points));
  scan.mutable_sensor_pose()->mutable_position()->set_x(100);
  v1::IntegrateScanResponse answer;
  ASSERT_TRUE(Integrate(scan, &answer).ok());
  EXPECT_EQ(answer.rays_in_workspace(), 0u);
  EXPECT_EQ(answer.points_in_workspace(), 0u);
  // The workspace is not reached, and the points lie beyond the range (the sensor's first scan
  // also has no misses).
  ASSERT_GE(answer.warnings_size(), 2);
  EXPECT_EQ(answer.warnings(0).code(), v1::SCAN_WARNING_CODE_NO_WORKSPACE_VOXEL);
  EXPECT_THAT(answer.warnings(0).message(),
              HasSubstr("no point or ray of the scan reached the workspace box"));
  EXPECT_EQ(answer.warnings(1).code(), v1::SCAN_WARNING_CODE_EVERY_POINT_BEYOND_RANGE);
  EXPECT_THAT(answer.warnings(1).message(), HasSubstr("Vantage takes metres"));
  v1::PlanViewsResponse response;
  ExpectStatus(Plan(PlanRequest(id), &response), grpc::StatusCode::FAILED_PRECONDITION,
               "1 scan was integrated, but no point or ray of them reached the workspace box");
  ExpectStatus(Plan(PlanRequest(id), &response), grpc::StatusCode::FAILED_PRECONDITION,
               "the session's scans were warned of: no point or ray in the workspace (1 scan), "
               "every point beyond range (1 scan), no misses (1 scan)");
  // A scan that sees the sphere: every point in the box, no warning, and the plan goes ahead.
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(1, 0, 0)), &answer).ok());
  EXPECT_EQ(answer.points_in_workspace(), answer.points());
  EXPECT_GE(answer.rays_in_workspace(), answer.points());
  EXPECT_EQ(answer.warnings_size(), 0);
  EXPECT_TRUE(Plan(PlanRequest(id), &response).ok());
  // The session counts what it was warned of, by code.
  std::map<int, std::uint64_t> counts;
  const v1::Session described = Get(id);
  for (const v1::ScanWarningCount& counted : described.scan_warnings()) {
    counts[counted.code()] = counted.count();
  }
  EXPECT_EQ(counts[v1::SCAN_WARNING_CODE_NO_WORKSPACE_VOXEL], 1u);
  EXPECT_EQ(counts[v1::SCAN_WARNING_CODE_EVERY_POINT_BEYOND_RANGE], 1u);
}

TEST_F(ServiceTest, BadPlanRequestsNameTheField) {
  const std::string id = Create();
  v1::PlanViewsResponse response;
  ExpectStatus(Plan(PlanRequest(id), &response), grpc::StatusCode::FAILED_PRECONDITION, "scan");
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(1, 0, 0))).ok());
  const auto expect = [&](const v1::PlanViewsRequest& request, grpc::StatusCode code,
                          const std::string& text) {
    v1::PlanViewsResponse ignored;
    ExpectStatus(Plan(request, &ignored), code, text);
  };
  v1::PlanViewsRequest request = PlanRequest(id);
  request.mutable_metric()->set_name("magic");
  expect(request, grpc::StatusCode::INVALID_ARGUMENT, "unknown metric 'magic'; available: ");
  request = PlanRequest(id);
  request.mutable_synthesis()->set_name("grid");
  expect(request, grpc::StatusCode::INVALID_ARGUMENT, "unknown synthesis method 'grid'");
  request = PlanRequest(id);
  (*request.mutable_synthesis()->mutable_params())["radious"] = "1";
  expect(request, grpc::StatusCode::INVALID_ARGUMENT, "unknown parameter 'radious'");
  request = PlanRequest(id);
  (*request.mutable_synthesis()->mutable_params())["count"] = "many";
  expect(request, grpc::StatusCode::INVALID_ARGUMENT, "parameter 'count'");
  request = PlanRequest(id);
  request.set_top_k(0);
  expect(request, grpc::StatusCode::INVALID_ARGUMENT, "top_k");
  request = PlanRequest(id);
  request.set_motion_cost_weight(1);
  expect(request, grpc::StatusCode::INVALID_ARGUMENT, "current_robot_pose");
  request = PlanRequest(id);
  request.mutable_current_robot_pose()->mutable_orientation()->set_w(5);
  expect(request, grpc::StatusCode::INVALID_ARGUMENT, "current_robot_pose.orientation");
  request = PlanRequest(id);
  request.set_min_overlap(2);
  expect(request, grpc::StatusCode::INVALID_ARGUMENT, "min_overlap");
  request = PlanRequest(id);
  request.set_engine(static_cast<v1::Engine>(9));
  expect(request, grpc::StatusCode::INVALID_ARGUMENT, "engine");
  request = PlanRequest(id);
  request.set_ray_stride(65);
  expect(request, grpc::StatusCode::INVALID_ARGUMENT, "ray_stride must be in [0, 64]");
  request.set_ray_stride(4000000000u);
  expect(request, grpc::StatusCode::INVALID_ARGUMENT, "ray_stride");
  request = PlanRequest(id);
  request.set_coarse_stride(65);
  expect(request, grpc::StatusCode::INVALID_ARGUMENT, "coarse_stride must be in [0, 64]");
  request = PlanRequest(id);
  request.set_shortlist(10001);
  expect(request, grpc::StatusCode::INVALID_ARGUMENT, "shortlist must be in [1, 10000]");
  request = PlanRequest("missing");
  expect(request, grpc::StatusCode::NOT_FOUND, "session_id 'missing'");
}

TEST_F(ServiceTest, BadEvaluateAndVoxelRequestsNameTheField) {
  const std::string id = Create();
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(1, 0, 0))).ok());
  const auto evaluate = [&](const v1::EvaluateViewsRequest& request) {
    grpc::ClientContext context;
    v1::EvaluateViewsResponse response;
    return stub_->EvaluateViews(&context, request, &response);
  };
  v1::EvaluateViewsRequest request;
  request.set_session_id(id);
  ExpectStatus(evaluate(request), grpc::StatusCode::INVALID_ARGUMENT,
               "sensor_poses and robot_states are empty");
  ToProto(LookAt(Vec3(1, 0, 0), Vec3::Zero()), request.add_sensor_poses());
  ToProto(LookAt(Vec3(1, 0, 0), Vec3::Zero()), request.add_sensor_poses());
  request.mutable_sensor_poses(1)->mutable_position()->set_z(std::nan(""));
  ExpectStatus(evaluate(request), grpc::StatusCode::INVALID_ARGUMENT, "sensor_poses[1].position");
  request.mutable_sensor_poses(1)->mutable_position()->set_z(0);
  request.mutable_metric()->set_name("magic");
  ExpectStatus(evaluate(request), grpc::StatusCode::INVALID_ARGUMENT, "unknown metric");
  request.mutable_metric()->set_name("fig");
  for (int i = 0; i < 10000; ++i) *request.add_sensor_poses() = request.sensor_poses(0);
  ExpectStatus(evaluate(request), grpc::StatusCode::RESOURCE_EXHAUSTED, "sensor_poses");

  v1::GetVoxelsRequest voxels;
  voxels.set_session_id(id);
  voxels.add_classes(static_cast<v1::VoxelClass>(42));
  grpc::Status status;
  ReadVoxels(*stub_, voxels, &status);
  ExpectStatus(status, grpc::StatusCode::INVALID_ARGUMENT, "classes");
  voxels.clear_classes();
  voxels.set_batch_size(0);
  ReadVoxels(*stub_, voxels, &status);
  ExpectStatus(status, grpc::StatusCode::INVALID_ARGUMENT, "batch_size");
  voxels.clear_batch_size();
  ToProto(Vec3(1, 1, 1), voxels.mutable_box()->mutable_min());
  ReadVoxels(*stub_, voxels, &status);
  ExpectStatus(status, grpc::StatusCode::INVALID_ARGUMENT, "box.min.x");
}

}  // namespace

}  // namespace vantage::server
