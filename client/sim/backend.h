// Where vantage-sim's planning happens: a vantage-server over gRPC, or core in this process.
// The reconstruction loop is the same for both.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vantage/planner.h"

namespace vantage::sim_client {

struct SessionSpec {
  PartialModelConfig model;
  SensorConfig sensor;
  FreeFlyerConfig robot;
};

struct PlanQuery {
  std::string synthesis;
  ParamMap synthesis_params;
  std::string metric;
  ParamMap metric_params;
  EngineKind engine = EngineKind::kFast;
  int top_k = 1;
  double min_relative_information = 0;  // stop suggestion; 0 disables
};

struct PlanAnswer {
  std::vector<Pose> views;  // best first
  double best_score = 0;
  bool stop = false;
  std::string stop_reason;  // when stop
  double plan_ms = 0;       // the planner's own time
  std::uint32_t candidates = 0;
  std::uint32_t feasible = 0;
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual Status CreateSession(const SessionSpec& spec) = 0;
  // Points in the sensor frame; a point beyond max_range only clears free space.
  virtual Status Integrate(const std::vector<Vec3>& points, const Pose& sensor_pose,
                           double max_range) = 0;
  virtual StatusOr<PlanAnswer> Plan(const PlanQuery& query) = 0;
  // Centres of the occupied workspace voxels.
  virtual StatusOr<std::vector<Vec3>> OccupiedCentres() = 0;
  // The model as an OctoMap .bt file.
  virtual Status ExportModel(const std::string& path) = 0;
  // Ends the session.
  virtual void Close() = 0;
};

// core in this process, on a pool of `threads` (0: one per core).
std::unique_ptr<Backend> MakeInProcessBackend(std::size_t threads = 0);
// A vantage-server at `address`; unavailable servers fail at CreateSession with a clear message.
std::unique_ptr<Backend> MakeGrpcBackend(const std::string& address);

}  // namespace vantage::sim_client
