#include "vantage/session.h"

#include "buffer_pool.h"
#include "scan_diagnostics.h"

namespace vantage {

namespace {

// The navigation settings against the robot; an arm's link body (its meshes read, so that a
// session does not start with links it cannot check) when navigation is on, else null.
StatusOr<std::shared_ptr<const LinkBody>> CheckNavigation(
    const SessionConfig& config, const std::shared_ptr<const Robot>& robot) {
  if (!config.navigation.enabled) {
    if (config.robot.kind == RobotKind::kDrone) {
      return Status::InvalidArgument(
          "a drone needs navigation.enabled: its stand-off from occupied and unknown space "
          "(navigation.body_radius) and its paths are the navigation map's");
    }
    return std::shared_ptr<const LinkBody>();
  }
  if (config.robot.kind != RobotKind::kFreeFlyer && config.robot.kind != RobotKind::kDrone &&
      config.robot.kind != RobotKind::kArm) {
    return Status::InvalidArgument(
        std::string("navigation is for robots that fly (free_flyer, drone) and arms; "
                    "this session's robot is ") +
        RobotKindName(config.robot.kind));
  }
  const Box limits = MovementLimits(config.robot);
  VANTAGE_RETURN_IF_ERROR(
      ValidateNavigationConfig(config.navigation, config.model.resolution, limits));
  const Status map =
      ValidateModelConfig(NavigationModelConfig(config.navigation, config.model, limits));
  if (!map.ok()) return Status(map.code(), "navigation: " + map.message());
  if (robot->Links() == nullptr) return std::shared_ptr<const LinkBody>();
  StatusOr<std::shared_ptr<const LinkBody>> body =
      LinkBody::Make(robot, config.navigation.link_radius);
  if (!body.ok()) return Status(body.status().code(), "robot.arm.urdf: " + body.status().message());
  return body;
}

}  // namespace

Status ValidateSessionConfig(const SessionConfig& config) {
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(config.model));
  VANTAGE_RETURN_IF_ERROR(ValidateSensorConfig(config.sensor));
  StatusOr<std::shared_ptr<const Robot>> robot = MakeRobot(config.robot);
  if (!robot.ok()) return robot.status();
  return CheckNavigation(config, *robot).status();
}

StatusOr<PlanningSession> PlanningSession::Create(const SessionConfig& config) {
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(config.model));
  StatusOr<PartialModel> model = PartialModel::Create(config.model);
  if (!model.ok()) return model.status();
  return Restore(config, std::move(*model), {});
}

PlanningSession::PlanningSession(SessionConfig config, PartialModel model,
                                 std::optional<PartialModel> navigation,
                                 std::shared_ptr<const Robot> robot)
    : config_(std::move(config)),
      model_(std::move(model)),
      navigation_(std::move(navigation)),
      sensor_(config_.sensor),
      robot_(std::move(robot)) {
  // Plans, stats and listings read the snapshot, and each scan updates it.
  model_.KeepSnapshot();
}

StatusOr<PlanningSession> PlanningSession::Restore(SessionConfig config, PartialModel model,
                                                   std::map<std::string, double> first_best_scores,
                                                   std::optional<PartialModel> navigation) {
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(config.model));
  VANTAGE_RETURN_IF_ERROR(ValidateSensorConfig(config.sensor));
  StatusOr<std::shared_ptr<const Robot>> robot = MakeRobot(config.robot);
  if (!robot.ok()) return robot.status();
  StatusOr<std::shared_ptr<const LinkBody>> link_body = CheckNavigation(config, *robot);
  if (!link_body.ok()) return link_body.status();
  if (model.resolution() != config.model.resolution) {
    return Status::InvalidArgument("the model's resolution differs from model.resolution");
  }
  if (!config.navigation.enabled) {
    navigation.reset();
  } else if (!navigation) {
    StatusOr<PartialModel> created = PartialModel::Create(
        NavigationModelConfig(config.navigation, config.model, MovementLimits(config.robot)));
    if (!created.ok()) return created.status();
    navigation = std::move(*created);
  }
  PlanningSession session(std::move(config), std::move(model), std::move(navigation),
                          std::move(*robot));
  session.link_body_ = std::move(*link_body);
  session.stop_tracker_ = StopTracker(std::move(first_best_scores));
  return session;
}

std::size_t PlanningSession::MemoryBytes() const {
  return model_.MemoryBytes() + model_.KeptSnapshotBytes() +
         (navigation_ ? navigation_->MemoryBytes() : 0);
}

StatusOr<PreparedScan> PlanningSession::Prepare(const Scan& scan) const {
  PreparedScan prepared;
  VANTAGE_RETURN_IF_ERROR(PrepareInto(scan, &prepared));
  return prepared;
}

Status PlanningSession::PrepareInto(const Scan& scan, PreparedScan* prepared) const {
  if (!scan.sensor_pose.matrix().allFinite()) {
    return Status::InvalidArgument("sensor_pose must be finite");
  }
  prepared->max_range = scan.max_range.value_or(config_.sensor.max_depth);
  prepared->region = scan.region;
  prepared->origin = scan.sensor_pose.translation();
  prepared->sensor_pose = scan.sensor_pose;
  prepared->frame = scan.frame;
  if (scan.frame == ScanFrame::kWorld) {
    prepared->points.assign(scan.points.begin(), scan.points.end());
    prepared->misses.assign(scan.misses.begin(), scan.misses.end());
  } else {
    prepared->points.resize(scan.points.size());
    prepared->misses.resize(scan.misses.size());
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      prepared->points[i] = scan.sensor_pose * scan.points[i];
    }
    const Eigen::Matrix3d rotation = scan.sensor_pose.linear();
    for (std::size_t i = 0; i < scan.misses.size(); ++i) {
      prepared->misses[i] = rotation * scan.misses[i];
    }
  }
  VANTAGE_RETURN_IF_ERROR(model_.ValidateScan(prepared->points, prepared->misses, prepared->origin,
                                              prepared->max_range));
  if (navigation_) {
    VANTAGE_RETURN_IF_ERROR(navigation_->ValidateScan(prepared->points, prepared->misses,
                                                      prepared->origin, prepared->max_range));
  }
  return Status::Ok();
}

StatusOr<IntegrationStats> PlanningSession::Integrate(const PreparedScan& scan,
                                                      const IntegrationOptions& options) {
  IntegrationOptions scan_options = options;
  if (scan.region) scan_options.region = scan.region;
  StatusOr<IntegrationStats> stats =
      model_.Integrate(scan.points, scan.misses, scan.origin, scan.max_range, scan_options);
  if (!stats.ok()) return stats;
  internal::AddScanWarnings(scan, config_.sensor, model_.WorkspaceBounds(),
                            /*first_scan=*/model_.scans_integrated() == 1, &*stats);
  if (!navigation_) return stats;
  // The same rays into the navigation map, clipped to its box (it checked the same scan).
  IntegrationOptions navigation_options = options;
  navigation_options.region = IntegrationRegion::kWorkspace;
  StatusOr<IntegrationStats> moved = navigation_->Integrate(scan.points, scan.misses, scan.origin,
                                                            scan.max_range, navigation_options);
  if (!moved.ok()) return moved.status();
  return stats;
}

StatusOr<IntegrationStats> PlanningSession::Integrate(const Scan& scan,
                                                      const IntegrationOptions& options) {
  // The world-frame copy in a kept buffer (buffer_pool.h).
  static internal::BufferPool<PreparedScan> prepared_scans(
      64u << 20, [](const PreparedScan& prepared) {
        return internal::VectorBytes(prepared.points) + internal::VectorBytes(prepared.misses);
      });
  const internal::BufferPool<PreparedScan>::Lease prepared(prepared_scans);
  VANTAGE_RETURN_IF_ERROR(PrepareInto(scan, &*prepared));
  return Integrate(*prepared, options);
}

StatusOr<PlannedViews> PlanningSession::Plan(const Planner& planner, const PlanRequest& request,
                                             const StopCriteria& criteria,
                                             const StopCheck& stop) const {
  VANTAGE_RETURN_IF_ERROR(ValidateStopCriteria(criteria));
  PlanRequest with_map = request;
  if (navigation_) {
    with_map.navigation_map = &*navigation_;
    with_map.navigation = config_.navigation;
    with_map.link_body = link_body_;
  }
  // Read before the plan: once it calls model_released, scans may change the model.
  const std::uint64_t scans = model_.scans_integrated();
  StatusOr<PlanResult> plan = planner.Plan(model_, sensor_, *robot_, with_map, stop);
  if (!plan.ok()) return plan.status();
  PlannedViews planned;
  planned.scans = scans;
  planned.stop = stop_tracker_.Suggest(*plan, request.metric, scans, criteria);
  planned.plan = std::move(*plan);
  return planned;
}

StatusOr<Path> PlanningSession::PlanPath(const Pose& start_body, const Pose& goal_body,
                                         std::optional<UnknownSpace> unknown, PathPlanner planner,
                                         PlanMemory* memory, const StopCheck& stop) const {
  if (!navigation_) {
    return Status::FailedPrecondition(
        "this session has no navigation map: create it with navigation.enabled");
  }
  if (memory != nullptr) {
    const std::uint64_t bytes = NavigationGrid::BytesFor(*navigation_);
    VANTAGE_RETURN_IF_ERROR(memory->Reserve(
        bytes, "the path's navigation snapshot (" + std::to_string(bytes >> 20) + " MiB)"));
  }
  const NavigationGrid grid(
      *navigation_, MakeNavigationQuery(config_.navigation, unknown, start_body.translation()));
  VANTAGE_RETURN_IF_ERROR(PollStop(stop));
  PathOptions options;
  options.time_limit_s = config_.navigation.path_time_limit_s;
  options.planner = planner;
  return vantage::PlanPath(grid, start_body, goal_body, options, stop);
}

StatusOr<Path> PlanningSession::PlanArmPath(const RobotState& start,
                                            const std::optional<RobotState>& goal_state,
                                            const Pose& goal_sensor_pose,
                                            std::optional<UnknownSpace> unknown, PlanMemory* memory,
                                            const StopCheck& stop) const {
  if (!navigation_ || !link_body_) {
    return Status::FailedPrecondition(
        "this session plans no arm paths: create it with an arm and navigation.enabled");
  }
  VANTAGE_RETURN_IF_ERROR(robot_->ValidateState(start, "start_robot_state"));
  if (goal_state) VANTAGE_RETURN_IF_ERROR(robot_->ValidateState(*goal_state, "goal_robot_state"));
  if (memory != nullptr) {
    const std::uint64_t bytes = NavigationGrid::BytesFor(*navigation_);
    VANTAGE_RETURN_IF_ERROR(memory->Reserve(
        bytes, "the path's navigation snapshot (" + std::to_string(bytes >> 20) + " MiB)"));
  }
  const NavigationGrid grid(
      *navigation_,
      MakeNavigationQuery(config_.navigation, unknown, robot_->SensorPose(start).translation()));
  VANTAGE_RETURN_IF_ERROR(PollStop(stop));
  const LinkCollision links(grid, link_body_, start);
  std::optional<RobotState> goal = goal_state;
  if (!goal) {
    if (!robot_->StateForSensorPose(goal_sensor_pose)) {
      return Status::InvalidArgument("goal_sensor_pose: the robot cannot reach this view");
    }
    goal = robot_->StateForSensorPoseWhere(goal_sensor_pose, [&links](const RobotState& state) {
      return !links.CollidingLink(state);
    });
    if (!goal) {
      return Status::FailedPrecondition(
          "goal_sensor_pose: every arm state for the view puts a link in an obstacle (occupied "
          "space, or unknown space under the strict policy)");
    }
  }
  PathOptions options;
  options.time_limit_s = config_.navigation.path_time_limit_s;
  return PlanJointPath(links, start, *goal, options, stop);
}

StatusOr<Pose> PlanningSession::BodyPoseForView(const Pose& sensor_pose,
                                                const std::string& field) const {
  const std::optional<RobotState> state = robot_->StateForSensorPose(sensor_pose);
  if (!state) return Status::InvalidArgument(field + ": the robot cannot reach this view");
  const std::optional<Pose> body = robot_->FlyingBodyPose(*state);
  if (!body) return Status::InvalidArgument(field + ": the session's robot does not fly");
  return *body;
}

}  // namespace vantage
