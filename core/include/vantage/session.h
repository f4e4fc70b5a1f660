// A planning session: one partial model with its sensor, robot and stop policy, and the scans
// that feed it. The server holds one per client session; the reconstruction loop runs over one in
// this process or behind the service alike (ReconstructionBackend).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/arm_navigation.h"
#include "vantage/navigation.h"
#include "vantage/partial_model.h"
#include "vantage/planner.h"
#include "vantage/robot.h"
#include "vantage/robots.h"
#include "vantage/sensor.h"
#include "vantage/stop_policy.h"

namespace vantage {

// Everything a session is made of.
struct SessionConfig {
  PartialModelConfig model;
  SensorConfig sensor;
  RobotConfig robot;
  // Where the robot moves: off by default (views are then reached by straight lines).
  NavigationConfig navigation;
};

// OK or the first invalid_argument, naming the field ("model.resolution ...").
Status ValidateSessionConfig(const SessionConfig& config);

enum class ScanFrame {
  kSensor,  // relative to the sensor pose (optical frame)
  kWorld,   // already in the world frame
};

// A range scan as a sensor gives it.
struct Scan {
  Pose sensor_pose = Pose::Identity();  // sensor-to-world, when the points were taken
  std::vector<Vec3> points;             // end points, in `frame`
  // Rays without a return: unit directions, in `frame`; each clears free space out to max_range.
  std::vector<Vec3> misses;
  ScanFrame frame = ScanFrame::kSensor;
  // Points farther than this from the sensor only clear free space; <= 0: unlimited (no misses
  // then). Empty: the sensor's max depth.
  std::optional<double> max_range;
  // Where the scan updates the model; empty: the session's (model.integration_region).
  std::optional<IntegrationRegion> region;
};

// A plan, and what the stop policy makes of it.
struct PlannedViews {
  PlanResult plan;
  StopSuggestion stop;
  std::uint64_t scans = 0;  // the scans of the model the plan was made on
};

// Where a reconstruction's scans go and its plans come from: a session in this process, or one
// behind the service.
class ReconstructionBackend {
 public:
  virtual ~ReconstructionBackend() = default;
  virtual StatusOr<IntegrationStats> Integrate(const Scan& scan) = 0;
  virtual StatusOr<PlannedViews> Plan(const PlanRequest& request, const StopCriteria& criteria) = 0;
};

// A scan in the world frame, checked against the session's model: what Integrate applies.
struct PreparedScan {
  std::vector<Vec3> points;  // world frame
  std::vector<Vec3> misses;
  Pose sensor_pose = Pose::Identity();
  ScanFrame frame = ScanFrame::kSensor;  // the frame the caller gave them in
  Vec3 origin = Vec3::Zero();
  double max_range = 0;
  std::optional<IntegrationRegion> region;
};

class PlanningSession {
 public:
  static StatusOr<PlanningSession> Create(const SessionConfig& config);
  // A session as it was: its configuration, its model and the first best scores of its plans (a
  // restored snapshot), and its navigation map (empty: a new one, when navigation is enabled).
  // The model's resolution is the configuration's.
  static StatusOr<PlanningSession> Restore(SessionConfig config, PartialModel model,
                                           std::map<std::string, double> first_best_scores,
                                           std::optional<PartialModel> navigation = {});

  const SessionConfig& config() const { return config_; }
  const PartialModel& model() const { return model_; }
  // The navigation map, when the configuration enables one.
  const PartialModel* navigation_map() const { return navigation_ ? &*navigation_ : nullptr; }
  // The model's memory (its octree and its kept snapshot) and the navigation map's.
  std::size_t MemoryBytes() const;
  const Sensor& sensor() const { return sensor_; }
  const Robot& robot() const { return *robot_; }
  StopTracker& stop_tracker() const { return stop_tracker_; }

  // The scan into the model; invalid input (named) leaves the model unchanged. Not to overlap any
  // other call on the session.
  StatusOr<IntegrationStats> Integrate(const Scan& scan, const IntegrationOptions& options = {});
  // The same in two steps, for a caller that records the scan in between (a journal): Prepare
  // checks everything the model would and changes nothing.
  StatusOr<PreparedScan> Prepare(const Scan& scan) const;
  StatusOr<IntegrationStats> Integrate(const PreparedScan& scan,
                                       const IntegrationOptions& options = {});

  // A path for the robot's body through the navigation map (failed_precondition without one; see
  // vantage::PlanPath for the rest). `memory` (may be null) is charged the snapshot first.
  StatusOr<Path> PlanPath(const Pose& start_body, const Pose& goal_body,
                          std::optional<UnknownSpace> unknown, PathPlanner planner,
                          PlanMemory* memory, const StopCheck& stop = {}) const;
  // An arm's joint-space path through the navigation map from `start` to `goal_state`, or (without
  // one) to a state for the view at `goal_sensor_pose` whose links are clear: failed_precondition
  // when the session has no navigation map or its robot no links, or when no state for the view
  // keeps the links clear; see vantage::PlanJointPath for the rest.
  StatusOr<Path> PlanArmPath(const RobotState& start, const std::optional<RobotState>& goal_state,
                             const Pose& goal_sensor_pose, std::optional<UnknownSpace> unknown,
                             PlanMemory* memory, const StopCheck& stop = {}) const;
  // Whether the session plans an arm's paths (navigation with a robot that has links).
  bool plans_arm_paths() const { return link_body_ != nullptr; }
  // The body pose that puts the sensor at `sensor_pose` (invalid_argument naming `field` when the
  // robot cannot reach it).
  StatusOr<Pose> BodyPoseForView(const Pose& sensor_pose, const std::string& field) const;

  // A plan with the stop policy's suggestion (the budget counts the model's scans). May run
  // concurrently with other plans and readers.
  StatusOr<PlannedViews> Plan(const Planner& planner, const PlanRequest& request,
                              const StopCriteria& criteria, const StopCheck& stop = {}) const;

 private:
  // Prepare, into `prepared` (whose buffers it reuses).
  Status PrepareInto(const Scan& scan, PreparedScan* prepared) const;
  PlanningSession(SessionConfig config, PartialModel model, std::optional<PartialModel> navigation,
                  std::shared_ptr<const Robot> robot);

  SessionConfig config_;
  PartialModel model_;
  std::optional<PartialModel> navigation_;
  Sensor sensor_;
  std::shared_ptr<const Robot> robot_;         // shared by copies; robots are immutable
  std::shared_ptr<const LinkBody> link_body_;  // an arm's, with a navigation map
  mutable StopTracker stop_tracker_;
};

// A planning session in this process as a reconstruction backend.
class LocalBackend final : public ReconstructionBackend {
 public:
  // Both must outlive the backend; integration runs with `options` (its pool, say).
  LocalBackend(PlanningSession& session, const Planner& planner, IntegrationOptions options = {})
      : session_(session), planner_(planner), options_(options) {}

  StatusOr<IntegrationStats> Integrate(const Scan& scan) override {
    return session_.Integrate(scan, options_);
  }
  StatusOr<PlannedViews> Plan(const PlanRequest& request, const StopCriteria& criteria) override {
    return session_.Plan(planner_, request, criteria);
  }

 private:
  PlanningSession& session_;
  const Planner& planner_;
  IntegrationOptions options_;
};

}  // namespace vantage
