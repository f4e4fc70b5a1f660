// Robots other than the free flyer through the service: an arm's session plans views its arm can
// reach, each with its joint values; EvaluateViews takes robot states; a turntable's; the robot
// configuration checked field by field; a free flyer's body pose refused where it means nothing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "service_helpers.h"

namespace vantage::server {
namespace {

using test::SmallConfig;
using test::SphereScan;
using ::testing::HasSubstr;

// The UR5's standard DH table, its base 0.5 m from the sphere.
v1::SessionConfig ArmConfig() {
  v1::SessionConfig config = SmallConfig();
  test::SetUr5Dh(Vec3(0.5, 0, 0), config.mutable_robot()->mutable_arm());
  return config;
}

class RobotsServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ServerOptions options;
    options.listen = "127.0.0.1:0";
    options.threads = 2;
    server_ = VantageServer::Start(options).value();
    stub_ = v1::ViewPlanner::NewStub(server_->InProcessChannel());
  }
  grpc::Status Create(const v1::SessionConfig& config, std::string* id) {
    grpc::ClientContext context;
    v1::CreateSessionRequest request;
    *request.mutable_config() = config;
    v1::Session session;
    const grpc::Status status = stub_->CreateSession(&context, request, &session);
    *id = session.session_id();
    return status;
  }
  grpc::Status Integrate(const v1::IntegrateScanRequest& request) {
    grpc::ClientContext context;
    v1::IntegrateScanResponse response;
    return stub_->IntegrateScan(&context, request, &response);
  }
  grpc::Status Plan(const v1::PlanViewsRequest& request, v1::PlanViewsResponse* response) {
    grpc::ClientContext context;
    return stub_->PlanViews(&context, request, response);
  }
  grpc::Status Evaluate(const v1::EvaluateViewsRequest& request,
                        v1::EvaluateViewsResponse* response) {
    grpc::ClientContext context;
    return stub_->EvaluateViews(&context, request, response);
  }

  std::unique_ptr<VantageServer> server_;
  std::unique_ptr<v1::ViewPlanner::Stub> stub_;
};

void ExpectInvalid(const grpc::Status& status, const std::string& text) {
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr(text));
}

TEST_F(RobotsServiceTest, AnArmPlansViewsItCanReachWithItsJoints) {
  std::string id;
  ASSERT_TRUE(Create(ArmConfig(), &id).ok());
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(0.6, 0, 0.2))).ok());
  v1::PlanViewsRequest plan;
  plan.set_session_id(id);
  plan.mutable_synthesis()->set_name("view_sphere");
  (*plan.mutable_synthesis()->mutable_params())["count"] = "48";
  (*plan.mutable_synthesis()->mutable_params())["radius"] = "0.5";
  plan.set_top_k(48);
  v1::PlanViewsResponse planned;
  ASSERT_TRUE(Plan(plan, &planned).ok());
  // The far side of the sphere is beyond the arm: some candidates are infeasible, not all.
  EXPECT_EQ(planned.candidates(), 48u);
  EXPECT_GT(planned.feasible(), 4u);
  EXPECT_LT(planned.feasible(), 48u);
  ASSERT_GT(planned.views_size(), 0);
  // The states' variables are the arm's joints, named as its DH rows are.
  EXPECT_THAT(planned.robot_state_names(),
              ::testing::ElementsAre("joint1", "joint2", "joint3", "joint4", "joint5", "joint6"));
  for (const v1::ScoredView& view : planned.views()) {
    EXPECT_EQ(view.robot_state_size(), 6);
    EXPECT_FALSE(view.has_robot_pose());  // a body pose is a free flyer's
  }
  // The best view's joints, evaluated as a robot state, give that view and its score again.
  v1::EvaluateViewsRequest evaluate;
  evaluate.set_session_id(id);
  *evaluate.add_robot_states()->mutable_values() = planned.views(0).robot_state();
  v1::EvaluateViewsResponse evaluated;
  ASSERT_TRUE(Evaluate(evaluate, &evaluated).ok());
  ASSERT_EQ(evaluated.views_size(), 1);
  EXPECT_TRUE(evaluated.views(0).feasible());
  EXPECT_DOUBLE_EQ(evaluated.views(0).score(), planned.views(0).score());
  EXPECT_EQ(evaluated.robot_state_names_size(), 6);
  Pose planned_pose, evaluated_pose;
  ASSERT_TRUE(FromProto(planned.views(0).sensor_pose(), "a", &planned_pose).ok());
  ASSERT_TRUE(FromProto(evaluated.views(0).sensor_pose(), "b", &evaluated_pose).ok());
  EXPECT_LT((planned_pose.matrix() - evaluated_pose.matrix()).norm(), 1e-9);
  // The current state prices the motion to each view.
  plan.set_motion_cost_weight(0.1);
  *plan.mutable_current_robot_state() = planned.views(0).robot_state();
  v1::PlanViewsResponse priced;
  ASSERT_TRUE(Plan(plan, &priced).ok());
  EXPECT_GT(priced.views(priced.views_size() - 1).motion_cost(), 0.0);
}

TEST_F(RobotsServiceTest, BadArmsAndBodyPosesAreRefusedNamingTheField) {
  std::string id;
  v1::SessionConfig config = ArmConfig();
  config.mutable_robot()->mutable_arm()->mutable_dh(0)->set_min(1);
  config.mutable_robot()->mutable_arm()->mutable_dh(0)->set_max(0);
  ExpectInvalid(Create(config, &id), "robot.arm.dh[0].min must be <= max");
  config = SmallConfig();
  v1::ArmRobot* arm = config.mutable_robot()->mutable_arm();
  arm->set_urdf("<robot name=\"r\"><link name=");
  arm->set_base_link("base");
  arm->set_tip_link("tool");
  ExpectInvalid(Create(config, &id), "robot.arm.urdf does not parse");
  arm->set_urdf(
      "<robot name=\"r\"><link name=\"base\"/><link name=\"tool\"/><joint name=\"j\" "
      "type=\"fixed\"><parent link=\"base\"/><child link=\"tool\"/></joint></robot>");
  arm->set_tip_link("camera");
  ExpectInvalid(Create(config, &id), "robot.arm.tip_link 'camera' is not a link of the URDF");
  arm->set_tip_link("tool");
  ExpectInvalid(Create(config, &id), "robot.arm: the chain has no joints");
  config.mutable_robot()->mutable_turntable();  // a turntable needs its sensor pose
  ExpectInvalid(Create(config, &id), "robot.turntable.sensor_pose is required");

  ASSERT_TRUE(Create(ArmConfig(), &id).ok());
  v1::IntegrateScanRequest scan = SphereScan(id, Vec3(0.6, 0, 0.2));
  ToProto(Pose::Identity(), scan.mutable_robot_pose());
  ExpectInvalid(Integrate(scan), "robot_pose is a free flyer's body pose");
  v1::PlanViewsRequest plan;
  plan.set_session_id(id);
  ToProto(Pose::Identity(), plan.mutable_current_robot_pose());
  v1::PlanViewsResponse planned;
  ExpectInvalid(Plan(plan, &planned), "send current_robot_state");
  v1::EvaluateViewsRequest evaluate;
  evaluate.set_session_id(id);
  evaluate.add_robot_states()->add_values(0.1);
  v1::EvaluateViewsResponse evaluated;
  ExpectInvalid(Evaluate(evaluate, &evaluated), "robot_states[0] must have 6 joint values");
}

TEST_F(RobotsServiceTest, ATurntableScoresTheViewsOfItsAngles) {
  v1::SessionConfig config = SmallConfig();
  v1::TurntableRobot* table = config.mutable_robot()->mutable_turntable();
  ToProto(LookAt(Vec3(0.8, 0, 0.3), Vec3::Zero()), table->mutable_sensor_pose());
  std::string id;
  ASSERT_TRUE(Create(config, &id).ok());
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(0.8, 0, 0.3))).ok());
  v1::EvaluateViewsRequest evaluate;
  evaluate.set_session_id(id);
  for (double angle : {0.0, M_PI / 2, M_PI}) evaluate.add_robot_states()->add_values(angle);
  v1::EvaluateViewsResponse evaluated;
  ASSERT_TRUE(Evaluate(evaluate, &evaluated).ok());
  ASSERT_EQ(evaluated.views_size(), 3);
  // Turned by half a turn, the sensor looks at the side it has not seen: more to gain.
  EXPECT_GT(evaluated.views(2).score(), evaluated.views(0).score());
  Pose half_turn;
  ASSERT_TRUE(FromProto(evaluated.views(2).sensor_pose(), "pose", &half_turn).ok());
  EXPECT_TRUE(half_turn.translation().isApprox(Vec3(-0.8, 0, 0.3), 1e-9));
  for (const v1::ScoredView& view : evaluated.views()) EXPECT_TRUE(view.feasible());
  // What the session says of its robot.
  grpc::ClientContext context;
  v1::GetSessionRequest get;
  get.set_session_id(id);
  v1::Session session;
  ASSERT_TRUE(stub_->GetSession(&context, get, &session).ok());
  EXPECT_TRUE(session.config().robot().has_turntable());
  EXPECT_TRUE(session.config().robot().turntable().continuous());
}

TEST_F(RobotsServiceTest, ATurntableOnARailPlansItsStatesWithinTheSensorLimits) {
  v1::SessionConfig config = SmallConfig();
  v1::TurntableRobot* table = config.mutable_robot()->mutable_turntable();
  ToProto(LookAt(Vec3(0.8, 0, 0), Vec3::Zero()), table->mutable_sensor_pose());
  table->set_rail_min(-0.4);
  table->set_rail_max(0.4);
  // The sensor may not go below 0.05 m under the centre (a table top, say).
  v1::Box* limits = config.mutable_robot()->mutable_sensor_limits();
  ToProto(Box{Vec3(-2, -2, -0.05), Vec3(2, 2, 2)}, limits);
  std::string id;
  ASSERT_TRUE(Create(config, &id).ok());
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(0.8, 0, 0))).ok());
  v1::PlanViewsRequest plan;
  plan.set_session_id(id);
  plan.mutable_synthesis()->set_name("state_space");
  auto& params = *plan.mutable_synthesis()->mutable_params();
  params["sampling"] = "lattice";
  params["count"] = "25";  // 5 angles x 5 rail heights: -0.4, -0.2, 0, 0.2, 0.4
  params["max_off_axis_deg"] = "180";
  plan.set_top_k(25);
  v1::PlanViewsResponse planned;
  ASSERT_TRUE(Plan(plan, &planned).ok());
  // The lattice keeps the states the robot may take: the two lower heights are under the limit.
  EXPECT_EQ(planned.candidates(), 15u);
  EXPECT_EQ(planned.feasible(), 15u);
  for (const v1::ScoredView& view : planned.views()) {
    ASSERT_EQ(view.robot_state_size(), 2);
    EXPECT_GE(view.robot_state(1), -1e-12);
    EXPECT_GE(view.sensor_pose().position().z(), -0.05);
  }
  // A state below the limit is scored but said infeasible.
  v1::EvaluateViewsRequest evaluate;
  evaluate.set_session_id(id);
  v1::RobotState* low = evaluate.add_robot_states();
  low->add_values(0.0);
  low->add_values(-0.3);
  v1::EvaluateViewsResponse evaluated;
  ASSERT_TRUE(Evaluate(evaluate, &evaluated).ok());
  EXPECT_FALSE(evaluated.views(0).feasible());
  // The limits are part of the session's configuration.
  grpc::ClientContext context;
  v1::GetSessionRequest get;
  get.set_session_id(id);
  v1::Session session;
  ASSERT_TRUE(stub_->GetSession(&context, get, &session).ok());
  EXPECT_DOUBLE_EQ(session.config().robot().sensor_limits().min().z(), -0.05);

  // Refused: limits whose min is above their max, and limits on a free flyer.
  limits->mutable_min()->set_z(3);
  ExpectInvalid(Create(config, &id), "robot.sensor_limits");
  config = SmallConfig();
  ToProto(Box{Vec3(-1, -1, -1), Vec3(1, 1, 1)}, config.mutable_robot()->mutable_sensor_limits());
  ExpectInvalid(Create(config, &id), "a free flyer's position is bounded by robot.position_limits");
  // state_space asks for a robot with states to sample.
  ASSERT_TRUE(Create(SmallConfig(), &id).ok());
  ASSERT_TRUE(Integrate(SphereScan(id, Vec3(0.8, 0, 0))).ok());
  plan.set_session_id(id);
  ExpectInvalid(Plan(plan, &planned), "robot 'free_flyer' has no bounded state space");
}

TEST_F(RobotsServiceTest, ListMethodsListsTheRobotKinds) {
  grpc::ClientContext context;
  v1::ListMethodsResponse methods;
  ASSERT_TRUE(stub_->ListMethods(&context, {}, &methods).ok());
  std::vector<std::string> names;
  for (const v1::RobotKindInfo& kind : methods.robot_kinds()) {
    names.push_back(kind.name());
    EXPECT_FALSE(kind.description().empty());
    EXPECT_FALSE(kind.state().empty());
  }
  EXPECT_THAT(names, ::testing::ElementsAre("free_flyer", "arm", "turntable", "mobile_base",
                                            "composed", "drone"));
}

}  // namespace
}  // namespace vantage::server
