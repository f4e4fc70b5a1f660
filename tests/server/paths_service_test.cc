// Paths through the service: a session with a navigation map plans views with their reachability
// and paths, PlanPath answers with its statuses, bad input names its field, and the navigation map
// comes back after a restart with the paths it gave.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "service_helpers.h"

namespace vantage::server {
namespace {

namespace fs = std::filesystem;
using test::SmallConfig;
using ::testing::HasSubstr;

constexpr double kSphere = 0.15;

v1::SessionConfig NavigationConfig() {
  v1::SessionConfig config = SmallConfig();
  ToProto(Box{Vec3::Constant(-1.5), Vec3::Constant(1.5)},
          config.mutable_robot()->mutable_position_limits());
  v1::NavigationConfig* navigation = config.mutable_navigation();
  navigation->set_enabled(true);
  navigation->set_resolution(0.05);
  navigation->set_body_radius(0.15);
  navigation->set_clearing_radius(0.7);
  return config;
}

// The sphere from `eye`, in the sensor frame, with the rays that miss it sent as misses.
v1::IntegrateScanRequest SphereScanWithMisses(const std::string& id, const Vec3& eye,
                                              std::uint64_t sequence) {
  const Sensor sensor(SensorConfig{32, 24, 58, 45, 0.1, 3.0});
  const Pose pose = LookAt(eye, Vec3::Zero());
  std::vector<Vec3> points, misses;
  for (const Vec3& ray : sensor.rays()) {
    const std::optional<double> t =
        vantage::test::RaySphere(eye, pose.linear() * ray, Vec3::Zero(), kSphere);
    if (t) {
      points.push_back(*t * ray);
    } else {
      misses.push_back(ray);
    }
  }
  v1::IntegrateScanRequest request;
  request.set_session_id(id);
  request.set_points(PointsToBytes(points));
  request.set_miss_directions(PointsToBytes(misses));
  request.set_frame(v1::FRAME_SENSOR);
  request.set_sequence(sequence);
  ToProto(pose, request.mutable_sensor_pose());
  return request;
}

const Vec3 kStart(1, 0, 0);

class PathsService {
 public:
  explicit PathsService(const std::string& state_dir = "") {
    ServerOptions options;
    options.listen = "127.0.0.1:0";
    options.threads = 2;
    options.state_dir = state_dir;
    options.compact_records = 2;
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
  void Scan(const std::string& id) {
    std::uint64_t sequence = 1;
    for (const Vec3& eye : {kStart, Vec3(-0.2, 1, 0.3), Vec3(0, -1, -0.2)}) {
      grpc::ClientContext context;
      v1::IntegrateScanResponse response;
      ASSERT_TRUE(
          stub_->IntegrateScan(&context, SphereScanWithMisses(id, eye, sequence++), &response)
              .ok());
    }
  }
  v1::PlanViewsRequest PlanRequest(const std::string& id) const {
    v1::PlanViewsRequest request;
    request.set_session_id(id);
    (*request.mutable_synthesis()->mutable_params())["count"] = "64";
    (*request.mutable_synthesis()->mutable_params())["radius"] = "0.8";
    request.set_top_k(4);
    request.set_paths(2);
    request.set_path_planner(v1::PATH_PLANNER_GRID);
    ToProto(LookAt(kStart, Vec3::Zero()) * FreeFlyerConfig::DefaultSensorMount().inverse(),
            request.mutable_current_robot_pose());
    return request;
  }
  grpc::Status Plan(const v1::PlanViewsRequest& request, v1::PlanViewsResponse* response) {
    grpc::ClientContext context;
    return stub_->PlanViews(&context, request, response);
  }
  grpc::Status Path(const v1::PlanPathRequest& request, v1::PlanPathResponse* response) {
    grpc::ClientContext context;
    return stub_->PlanPath(&context, request, response);
  }

 private:
  std::unique_ptr<VantageServer> server_;
  std::unique_ptr<v1::ViewPlanner::Stub> stub_;
};

v1::PlanPathRequest PathRequest(const std::string& id, const Vec3& goal) {
  v1::PlanPathRequest request;
  request.set_session_id(id);
  ToProto(MakePose(kStart, Eigen::Quaterniond::Identity()), request.mutable_start_robot_pose());
  ToProto(MakePose(goal, Eigen::Quaterniond::Identity()), request.mutable_goal_robot_pose());
  request.set_path_planner(v1::PATH_PLANNER_GRID);
  return request;
}

v1::PlanPathRequest Optimistic(v1::PlanPathRequest request) {
  request.set_unknown_space(v1::UNKNOWN_SPACE_FREE);
  return request;
}

// Every waypoint segment, sampled finely, keeps the body off the true sphere.
void ExpectClearOfTheSphere(const v1::Path& path, double body) {
  ASSERT_GE(path.waypoints_size(), 2);
  for (int i = 1; i < path.waypoints_size(); ++i) {
    Pose a, b;
    ASSERT_TRUE(FromProto(path.waypoints(i - 1), "a", &a).ok());
    ASSERT_TRUE(FromProto(path.waypoints(i), "b", &b).ok());
    for (int s = 0; s <= 100; ++s) {
      const Vec3 p = a.translation() + (b.translation() - a.translation()) * (s / 100.0);
      ASSERT_GE(p.norm(), kSphere + body) << p.transpose();
    }
  }
}

TEST(PathsService, PlansReportReachabilityAndCarryPaths) {
  PathsService service;
  std::string id;
  ASSERT_TRUE(service.Create(NavigationConfig(), &id).ok());
  service.Scan(id);
  v1::PlanViewsResponse plan;
  const grpc::Status status = service.Plan(service.PlanRequest(id), &plan);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(plan.navigation_revision(), 3u);
  ASSERT_GT(plan.unreachable_size(), 0);
  for (const v1::ScoredView& view : plan.unreachable()) {
    EXPECT_NE(view.reachability(), v1::REACHABILITY_REACHABLE);
  }
  ASSERT_EQ(plan.views_size(), 4);
  for (int i = 0; i < plan.views_size(); ++i) {
    const v1::ScoredView& view = plan.views(i);
    EXPECT_EQ(view.reachability(), v1::REACHABILITY_REACHABLE);
    EXPECT_EQ(view.has_path(), i < 2) << i;
    if (!view.has_path()) continue;
    EXPECT_EQ(view.path().map_revision(), 3u);
    EXPECT_GE(view.path().min_clearance(), 0.15);
    Pose last;
    ASSERT_TRUE(
        FromProto(view.path().waypoints(view.path().waypoints_size() - 1), "w", &last).ok());
    Pose body;
    ASSERT_TRUE(FromProto(view.robot_pose(), "robot_pose", &body).ok());
    EXPECT_TRUE(last.isApprox(body, 1e-6));
    ExpectClearOfTheSphere(view.path(), 0.15);
  }
  EXPECT_GT(plan.timings().navigation_ms(), 0);
}

TEST(PathsService, PlanPathAnswersWithItsStatuses) {
  PathsService service;
  std::string id;
  ASSERT_TRUE(service.Create(NavigationConfig(), &id).ok());
  service.Scan(id);
  v1::PlanPathResponse response;
  // Round the sphere to the point opposite, which no scan has seen (its shadow): strictly
  // refused, optimistically gone round.
  grpc::Status status = service.Path(PathRequest(id, Vec3(-0.6, 0, 0)), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(status.error_message(), HasSubstr("the goal"));
  status = service.Path(Optimistic(PathRequest(id, Vec3(-0.6, 0, 0))), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.path().planner(), "grid");
  EXPECT_GT(response.path().length(), 1.6);
  ExpectClearOfTheSphere(response.path(), 0.15);
  // The goal inside the sphere's occupied shell, in never-seen space, beyond the box.
  status = service.Path(PathRequest(id, Vec3(0.14, 0, 0)), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(status.error_message(), HasSubstr("the goal"));
  status = service.Path(PathRequest(id, Vec3(0, 0, 1.3)), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(status.error_message(), HasSubstr("unknown"));
  status = service.Path(PathRequest(id, Vec3(0, 0, 2)), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(status.error_message(), HasSubstr("outside the navigation box"));
  // The start inside the sphere.
  v1::PlanPathRequest inside = PathRequest(id, Vec3(-0.6, 0, 0));
  ToProto(MakePose(Vec3(0.05, 0, 0), Eigen::Quaterniond::Identity()),
          inside.mutable_start_robot_pose());
  status = service.Path(inside, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(status.error_message(), HasSubstr("the start"));
  // A view as the goal: the body pose that gives it.
  v1::PlanPathRequest view = Optimistic(PathRequest(id, Vec3::Zero()));
  ToProto(LookAt(Vec3(-0.6, 0.1, 0), Vec3::Zero()), view.mutable_goal_sensor_pose());
  status = service.Path(view, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  Pose last;
  ASSERT_TRUE(
      FromProto(response.path().waypoints(response.path().waypoints_size() - 1), "w", &last).ok());
  EXPECT_TRUE(last.isApprox(
      LookAt(Vec3(-0.6, 0.1, 0), Vec3::Zero()) * FreeFlyerConfig::DefaultSensorMount().inverse(),
      1e-6));
}

TEST(PathsService, BadInputNamesItsField) {
  PathsService service;
  std::string id;
  ASSERT_TRUE(service.Create(NavigationConfig(), &id).ok());
  service.Scan(id);
  v1::PlanPathResponse response;
  v1::PlanPathRequest request = PathRequest(id, Vec3(-0.6, 0, 0));
  request.clear_start_robot_pose();
  EXPECT_THAT(service.Path(request, &response).error_message(), HasSubstr("start_robot_pose"));
  request = PathRequest(id, Vec3(-0.6, 0, 0));
  request.clear_goal_robot_pose();
  EXPECT_THAT(service.Path(request, &response).error_message(), HasSubstr("goal_robot_pose"));
  request = PathRequest(id, Vec3(-0.6, 0, 0));
  request.set_unknown_space(static_cast<v1::UnknownSpace>(9));
  EXPECT_THAT(service.Path(request, &response).error_message(), HasSubstr("unknown_space"));
  request = PathRequest(id, Vec3(-0.6, 0, 0));
  request.mutable_goal_robot_pose()->mutable_orientation()->set_w(3);
  const grpc::Status bad_pose = service.Path(request, &response);
  EXPECT_EQ(bad_pose.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(bad_pose.error_message(), HasSubstr("goal_robot_pose"));
  // Configurations.
  v1::SessionConfig config = NavigationConfig();
  config.mutable_navigation()->set_body_radius(-1);
  std::string other;
  EXPECT_THAT(service.Create(config, &other).error_message(), HasSubstr("navigation.body_radius"));
  config = NavigationConfig();
  config.mutable_navigation()->set_resolution(0.002);
  EXPECT_THAT(service.Create(config, &other).error_message(), HasSubstr("navigation.box"));
  // A session without navigation: the path fields are refused, PlanPath too.
  std::string plain;
  ASSERT_TRUE(service.Create(SmallConfig(), &plain).ok());
  service.Scan(plain);
  v1::PlanViewsResponse plan;
  EXPECT_THAT(service.Plan(service.PlanRequest(plain), &plan).error_message(),
              HasSubstr("navigation.enabled"));
  const grpc::Status no_map = service.Path(PathRequest(plain, Vec3(-0.6, 0, 0)), &response);
  EXPECT_EQ(no_map.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(no_map.error_message(), HasSubstr("navigation.enabled"));
}

TEST(PathsService, TheNavigationMapComesBackAfterARestart) {
  const std::string dir = ::testing::TempDir() + "/vantage_paths_" + std::to_string(getpid());
  fs::remove_all(dir);
  std::string id;
  v1::PlanPathResponse before;
  {
    PathsService service(dir);  // a compaction every 2 scans: a snapshot and one journaled scan
    ASSERT_TRUE(service.Create(NavigationConfig(), &id).ok());
    service.Scan(id);
    ASSERT_TRUE(service.Path(Optimistic(PathRequest(id, Vec3(-0.6, 0, 0))), &before).ok());
  }
  EXPECT_TRUE(fs::exists(dir + "/sessions/" + id + "/navigation-1.ot"));
  PathsService service(dir);
  v1::PlanPathResponse after;
  const grpc::Status status = service.Path(Optimistic(PathRequest(id, Vec3(-0.6, 0, 0))), &after);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(after.path().map_revision(), 3u);
  EXPECT_EQ(after.path().waypoints_size(), before.path().waypoints_size());
  EXPECT_DOUBLE_EQ(after.path().length(), before.path().length());
  fs::remove_all(dir);
}

TEST(PathsService, ADamagedNavigationSnapshotPutsTheSessionAside) {
  const std::string dir =
      ::testing::TempDir() + "/vantage_paths_damaged_" + std::to_string(getpid());
  fs::remove_all(dir);
  std::string id;
  {
    PathsService service(dir);
    ASSERT_TRUE(service.Create(NavigationConfig(), &id).ok());
    service.Scan(id);
  }
  const std::string file = dir + "/sessions/" + id + "/navigation-1.ot";
  ASSERT_TRUE(fs::exists(file));
  {
    std::fstream bytes(file, std::ios::in | std::ios::out | std::ios::binary);
    bytes.seekp(100);
    bytes.put('\x5a');
  }
  PathsService service(dir);
  v1::PlanPathResponse response;
  EXPECT_EQ(service.Path(PathRequest(id, Vec3(-0.6, 0, 0)), &response).error_code(),
            grpc::StatusCode::NOT_FOUND);
  EXPECT_FALSE(fs::exists(dir + "/sessions/" + id));
  EXPECT_TRUE(fs::exists(dir + "/quarantine"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vantage::server

namespace vantage::server {
namespace {

// A UR5 (standard DH) on a base 0.5 m from the sphere, with a navigation map where unknown space
// counts as free: only the scanned sphere is in the arm's way.
v1::SessionConfig ArmNavigationConfig() {
  v1::SessionConfig config = SmallConfig();
  test::SetUr5Dh(Vec3(0.5, 0, 0), config.mutable_robot()->mutable_arm());
  v1::NavigationConfig* navigation = config.mutable_navigation();
  navigation->set_enabled(true);
  navigation->set_resolution(0.05);
  navigation->set_unknown(v1::UNKNOWN_SPACE_FREE);
  navigation->set_link_radius(0.04);
  navigation->set_path_time_limit_s(5);
  return config;
}

// The arm raised above its base, its camera over the sphere; the same turned away from it.
const std::vector<double> kRaised{0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0};
const std::vector<double> kTurnedAway{M_PI, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0};

v1::PlanPathRequest ArmPathRequest(const std::string& id, const std::vector<double>& goal) {
  v1::PlanPathRequest request;
  request.set_session_id(id);
  for (double value : kRaised) request.add_start_robot_state(value);
  for (double value : goal) request.mutable_goal_robot_state()->add_values(value);
  return request;
}

TEST(PathsService, AnArmGetsJointPathsAndItsStatuses) {
  PathsService service;
  std::string id;
  const grpc::Status created = service.Create(ArmNavigationConfig(), &id);
  ASSERT_TRUE(created.ok()) << created.error_message();
  service.Scan(id);
  v1::PlanPathResponse response;
  grpc::Status status = service.Path(ArmPathRequest(id, kTurnedAway), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const v1::Path& path = response.path();
  ASSERT_GE(path.states_size(), 2);
  EXPECT_EQ(path.waypoints_size(), path.states_size());
  EXPECT_THAT(path.states(0).values(), ::testing::ElementsAreArray(kRaised));
  EXPECT_THAT(path.states(path.states_size() - 1).values(),
              ::testing::ElementsAreArray(kTurnedAway));
  EXPECT_GE(path.length(), M_PI - 1e-9);  // the pan turns half a turn at least
  EXPECT_GT(path.min_clearance(), 0.0);
  EXPECT_EQ(response.robot_state_names_size(), 6);  // the states' joints
  // Stretched out level towards the sphere: the forearm passes through it.
  status = service.Path(ArmPathRequest(id, {0, 0, 0, 0, 0, 0}), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(status.error_message(), HasSubstr("the goal puts link"));
  // A flying robot's fields, and states of the wrong size, are refused by name.
  v1::PlanPathRequest flying = ArmPathRequest(id, kTurnedAway);
  flying.clear_start_robot_state();
  ToProto(MakePose(kStart, Eigen::Quaterniond::Identity()), flying.mutable_start_robot_pose());
  status = service.Path(flying, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("start_robot_state is required for an arm"));
  status = service.Path(ArmPathRequest(id, {0, 1}), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("goal_robot_state must have 6 joint values"));
  v1::PlanPathRequest both = ArmPathRequest(id, kTurnedAway);
  ToProto(MakePose(kStart, Eigen::Quaterniond::Identity()), both.mutable_start_robot_pose());
  status = service.Path(both, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("one of start_robot_pose"));
  // The session's config keeps its link radius.
  v1::SessionConfig bad = ArmNavigationConfig();
  bad.mutable_navigation()->set_link_radius(0);
  std::string other;
  EXPECT_THAT(service.Create(bad, &other).error_message(), HasSubstr("navigation.link_radius"));
}

TEST(PathsService, AnArmsPlanCarriesJointPathsAlongTheVisitingOrder) {
  PathsService service;
  std::string id;
  ASSERT_TRUE(service.Create(ArmNavigationConfig(), &id).ok());
  service.Scan(id);
  v1::PlanViewsRequest request;
  request.set_session_id(id);
  (*request.mutable_synthesis()->mutable_params())["count"] = "48";
  (*request.mutable_synthesis()->mutable_params())["radius"] = "0.5";
  request.set_top_k(3);
  request.set_paths(1);
  request.set_visiting_paths(true);
  for (double value : kRaised) request.add_current_robot_state(value);
  v1::PlanViewsResponse plan;
  const grpc::Status status = service.Plan(request, &plan);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_GT(plan.views_size(), 0);
  ASSERT_EQ(plan.visiting_order_size(), plan.views_size());
  ASSERT_EQ(plan.visiting_paths_size(), plan.visiting_order_size()) << plan.visiting_paths_error();
  ASSERT_GE(plan.views(0).path().states_size(), 2) << plan.views(0).path_error();
  EXPECT_THAT(plan.views(0).path().states(0).values(), ::testing::ElementsAreArray(kRaised));
  std::vector<double> at = kRaised;
  for (int leg = 0; leg < plan.visiting_paths_size(); ++leg) {
    const v1::Path& path = plan.visiting_paths(leg);
    ASSERT_GE(path.states_size(), 2);
    const auto& view = plan.views(int(plan.visiting_order(leg)));
    EXPECT_THAT(path.states(0).values(), ::testing::ElementsAreArray(at)) << "leg " << leg;
    EXPECT_THAT(path.states(path.states_size() - 1).values(),
                ::testing::ElementsAreArray(view.robot_state()))
        << "leg " << leg;
    at.assign(view.robot_state().begin(), view.robot_state().end());
  }
  for (const v1::ScoredView& view : plan.unreachable()) {
    EXPECT_EQ(view.reachability(), v1::REACHABILITY_IN_COLLISION);
  }
}

}  // namespace
}  // namespace vantage::server
