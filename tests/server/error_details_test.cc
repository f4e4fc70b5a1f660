// Errors a program can read: INVALID_ARGUMENT carries a google.rpc.BadRequest with the field's
// path in the request, RESOURCE_EXHAUSTED a google.rpc.QuotaFailure naming the limit; answers
// label robot states with the robot's variable names, and a scan's answer says what it changed.
#include "vantage/wire/error_details.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"
#include "service_fixture.h"

namespace vantage::server {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::optional<std::string> FieldOf(std::string_view message,
                                   const google::protobuf::Descriptor* request) {
  return wire::FieldPathIn(message, *request);
}

TEST(FieldPathIn, TakesTheMessagesFirstWordWhenItIsAPathIntoTheRequest) {
  const auto* scan = v1::IntegrateScanRequest::descriptor();
  EXPECT_EQ(FieldOf("sensor_pose.orientation must be a unit quaternion", scan),
            "sensor_pose.orientation");
  EXPECT_EQ(FieldOf("points[1] is not finite", scan), "points[1]");
  EXPECT_EQ(FieldOf("miss_directions holds 7 bytes", scan), "miss_directions");
  EXPECT_EQ(FieldOf("frame: must be FRAME_SENSOR or FRAME_WORLD", scan), "frame");
  // A field below the top is found by its name when one path has it.
  EXPECT_EQ(FieldOf("model.resolution must be > 0", v1::CreateSessionRequest::descriptor()),
            "config.model.resolution");
  EXPECT_EQ(FieldOf("sensor.width must be in [1, 4096]", v1::CreateSessionRequest::descriptor()),
            "config.sensor.width");
}

TEST(FieldPathIn, FindsNothingWhereTheMessageNamesNoFieldOfTheRequest) {
  const auto* plan = v1::PlanViewsRequest::descriptor();
  EXPECT_EQ(FieldOf("unknown metric 'magic'; available: fig", plan), std::nullopt);
  EXPECT_EQ(FieldOf("the request does not parse", plan), std::nullopt);
  EXPECT_EQ(FieldOf("points[1] is not finite", plan), std::nullopt);
  EXPECT_EQ(FieldOf("points[x] is not finite", v1::IntegrateScanRequest::descriptor()),
            std::nullopt);
  EXPECT_EQ(FieldOf("", plan), std::nullopt);
  // "model data ..." is about the chunk's data, not config.model.
  EXPECT_EQ(FieldOf("model data is not an OctoMap .bt file", v1::ImportModelChunk::descriptor()),
            std::nullopt);
  // The model's and the navigation map's: not one field.
  EXPECT_EQ(FieldOf("resolution must be > 0", v1::CreateSessionRequest::descriptor()),
            std::nullopt);
  // A DH row's `a` is in several places of a session's config, and a word besides.
  EXPECT_EQ(FieldOf("a must be finite", v1::CreateSessionRequest::descriptor()), std::nullopt);
}

google::rpc::Status DetailsOf(const grpc::Status& status) {
  google::rpc::Status details;
  EXPECT_TRUE(details.ParseFromString(status.error_details())) << status.error_message();
  EXPECT_EQ(details.code(), int(status.error_code()));
  EXPECT_EQ(details.message(), status.error_message());
  return details;
}

google::rpc::BadRequest BadRequestOf(const grpc::Status& status) {
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  const google::rpc::Status details = DetailsOf(status);
  google::rpc::BadRequest bad_request;
  EXPECT_EQ(details.details_size(), 1);
  if (details.details_size() == 1) {
    EXPECT_TRUE(details.details(0).UnpackTo(&bad_request));
  }
  return bad_request;
}

google::rpc::QuotaFailure QuotaFailureOf(const grpc::Status& status) {
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  const google::rpc::Status details = DetailsOf(status);
  google::rpc::QuotaFailure quota;
  EXPECT_EQ(details.details_size(), 1);
  if (details.details_size() == 1) {
    EXPECT_TRUE(details.details(0).UnpackTo(&quota));
  }
  return quota;
}

TEST_F(ServiceTest, ABadScanSaysWhichFieldInABadRequest) {
  const std::string id = Create();
  v1::IntegrateScanRequest bad = test::SphereScan(id, Vec3(1, 0, 0.3));
  bad.mutable_sensor_pose()->mutable_orientation()->set_w(2);
  const grpc::Status status = Integrate(bad);
  const google::rpc::BadRequest bad_request = BadRequestOf(status);
  ASSERT_EQ(bad_request.field_violations_size(), 1);
  EXPECT_EQ(bad_request.field_violations(0).field(), "sensor_pose.orientation");
  EXPECT_EQ(bad_request.field_violations(0).description(), status.error_message());

  bad = test::SphereScan(id, Vec3(1, 0, 0.3));
  std::string points = bad.points();
  points.resize(points.size() - 5);
  bad.set_points(points);
  EXPECT_EQ(BadRequestOf(Integrate(bad)).field_violations(0).field(), "points");
}

TEST_F(ServiceTest, ABadConfigSaysWhichFieldInABadRequest) {
  v1::SessionConfig config = test::SmallConfig();
  config.mutable_sensor()->set_width(0);
  grpc::ClientContext context;
  v1::CreateSessionRequest request;
  *request.mutable_config() = config;
  v1::Session session;
  const grpc::Status status = stub_->CreateSession(&context, request, &session);
  const google::rpc::BadRequest bad_request = BadRequestOf(status);
  ASSERT_EQ(bad_request.field_violations_size(), 1);
  EXPECT_EQ(bad_request.field_violations(0).field(), "config.sensor.width");
}

TEST_F(ServiceTest, AnErrorThatNamesNoFieldHasNoBadRequest) {
  const std::string id = Create();
  v1::PlanViewsRequest request = PlanRequest(id);
  request.mutable_metric()->set_name("magic");
  v1::PlanViewsResponse response;
  const grpc::Status status = Plan(request, &response);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(DetailsOf(status).details_size(), 0);
}

TEST_F(ServiceTest, ALimitReachedIsAQuotaFailureNamingIt) {
  ServerOptions options;
  options.max_sessions = 1;
  StartServer(options);
  Create();
  grpc::ClientContext context;
  v1::CreateSessionRequest request;
  *request.mutable_config() = test::SmallConfig();
  v1::Session session;
  const grpc::Status status = stub_->CreateSession(&context, request, &session);
  const google::rpc::QuotaFailure quota = QuotaFailureOf(status);
  ASSERT_EQ(quota.violations_size(), 1);
  EXPECT_EQ(quota.violations(0).subject(), "server:max_sessions");
  EXPECT_THAT(quota.violations(0).description(), HasSubstr("maximum of 1 sessions"));
}

TEST_F(ServiceTest, TooManyPointsIsAQuotaFailureOfThePointLimit) {
  ServerOptions options;
  options.max_points = 10;
  StartServer(options);
  const std::string id = Create();
  const google::rpc::QuotaFailure quota =
      QuotaFailureOf(Integrate(test::SphereScan(id, Vec3(1, 0, 0.3))));
  ASSERT_EQ(quota.violations_size(), 1);
  EXPECT_EQ(quota.violations(0).subject(), "server:max_points");
}

TEST_F(ServiceTest, AFreeFlyersStatesAreNamed) {
  const std::string id = Create();
  EXPECT_THAT(Get(id).robot_state_names(), ElementsAre("x", "y", "z", "qw", "qx", "qy", "qz"));
  ASSERT_TRUE(Integrate(test::SphereScan(id, Vec3(1, 0, 0.3))).ok());
  v1::PlanViewsResponse response;
  ASSERT_TRUE(Plan(PlanRequest(id), &response).ok());
  EXPECT_THAT(response.robot_state_names(), ElementsAre("x", "y", "z", "qw", "qx", "qy", "qz"));
  ASSERT_GT(response.views_size(), 0);
  EXPECT_EQ(response.views(0).robot_state_size(), 7);
}

TEST_F(ServiceTest, AScansAnswerSaysWhatItChangedByClass) {
  const std::string id = Create();
  v1::IntegrateScanRequest scan = test::SphereScan(id, Vec3(1, 0, 0.3));
  scan.set_sequence(1);
  v1::IntegrateScanResponse first;
  ASSERT_TRUE(Integrate(scan, &first).ok());
  // From an empty model: everything known now is the scan's doing, and voxels only change class.
  const v1::ModelStats& stats = first.stats();
  EXPECT_GT(first.changed().occupied(), 0);
  EXPECT_EQ(first.changed().occupied(), std::int64_t(stats.occupied()));
  EXPECT_EQ(first.changed().free(), std::int64_t(stats.free()));
  EXPECT_EQ(first.changed().unknown(),
            std::int64_t(stats.unknown()) - std::int64_t(stats.workspace_voxels()));
  // The same scan again, by its sequence: integrated once, nothing changed.
  v1::IntegrateScanResponse again;
  ASSERT_TRUE(Integrate(scan, &again).ok());
  EXPECT_TRUE(again.duplicate());
  EXPECT_EQ(again.changed().occupied(), 0);
  EXPECT_EQ(again.changed().free(), 0);
  EXPECT_EQ(again.stats().occupied(), stats.occupied());
  // From the other side: the change is the difference of the two answers' stats.
  v1::IntegrateScanResponse second;
  ASSERT_TRUE(Integrate(test::SphereScan(id, Vec3(-1, 0, 0.3)), &second).ok());
  EXPECT_GT(second.changed().occupied(), 0);
  EXPECT_EQ(second.changed().occupied(),
            std::int64_t(second.stats().occupied()) - std::int64_t(stats.occupied()));
  EXPECT_EQ(second.changed().occupied() + second.changed().free() + second.changed().unknown(), 0);
}

}  // namespace
}  // namespace vantage::server
