// The reconstructor: the iterative loop of the paper's Fig. 1 (position, sense, update, plan)
// over abstract positioning and sensing callbacks, with stop criteria.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "vantage/planner.h"

namespace vantage {

// A range scan: end points in the world frame and the sensor origin they were seen from. A ray
// without a return may be given as a point beyond the sensor's max depth along it: it clears
// free space up to max depth and marks nothing occupied.
struct Scan {
  std::vector<Vec3> points;
  Vec3 origin = Vec3::Zero();
};

enum class StopReason {
  kNone,                 // go on
  kIterationBudget,      // max_iterations views taken
  kLowInformation,       // the NBV's expected information is below the threshold
  kNoFeasibleCandidate,  // synthesis left nothing feasible
};
const char* StopReasonName(StopReason reason);

struct StopCriteria {
  std::uint32_t max_iterations = 12;  // views sensed, the initial one included
  // Stop when the best score is below this (0 disables).
  double min_information = 0.0;
  // Stop when the best score is below this fraction of the first plan's best score (0 disables).
  double min_relative_information = 0.0;
};

// The criteria applied to one plan (the part that does not need the loop's history): used by
// the reconstructor and by the service's stop suggestion. first_best_score is the first plan's
// best score (the current one for the first plan).
StopReason SuggestStop(const PlanResult& plan, double first_best_score,
                       const StopCriteria& criteria);

struct ReconstructionStep {
  std::uint32_t iteration = 0;
  View view;                  // where the sensor was
  double expected_score = 0;  // the planner's score of this view (0 for the initial view)
  std::size_t points = 0;     // points the scan gave
  ModelStats model;           // after the update
  double plan_ms = 0;         // planning that chose the next view
};

struct ReconstructionResult {
  std::vector<ReconstructionStep> steps;
  StopReason stop_reason = StopReason::kNone;
};

class Reconstructor {
 public:
  // Moves the robot; a non-OK status ends the run with that status.
  using PositionFn = std::function<Status(const View&)>;
  // Senses at the current view.
  using SenseFn = std::function<StatusOr<Scan>(const View&)>;
  // Called after each step (progress reports).
  using StepFn = std::function<void(const ReconstructionStep&)>;

  Reconstructor(PartialModel& model, const Sensor& sensor, const Robot& robot,
                const Planner& planner, PositionFn position, SenseFn sense)
      : model_(model),
        sensor_(sensor),
        robot_(robot),
        planner_(planner),
        position_(std::move(position)),
        sense_(std::move(sense)) {}

  StatusOr<ReconstructionResult> Run(const View& initial_view, const PlanRequest& request,
                                     const StopCriteria& criteria, const StepFn& on_step = {},
                                     const StopCheck& stop = {});

 private:
  PartialModel& model_;
  const Sensor& sensor_;
  const Robot& robot_;
  const Planner& planner_;
  PositionFn position_;
  SenseFn sense_;
};

}  // namespace vantage
