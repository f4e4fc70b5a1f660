// The reconstructor: the iterative loop of the paper's Fig. 1 (position, sense, update, plan)
// over a backend that integrates and plans (a session in this process, or the service), with the
// stop policy of stop_policy.h.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "vantage/session.h"

namespace vantage {

struct ReconstructionStep {
  std::uint32_t iteration = 0;
  View view;                  // where the sensor was
  double expected_score = 0;  // the planner's score of this view (0 for the initial view)
  std::size_t points = 0;     // points the scan gave
  IntegrationStats integration;
  double sense_ms = 0;      // wall time of sensing
  double integrate_ms = 0;  // wall time of the backend's integration
  double plan_ms = 0;       // the planner's own time for the plan that followed (0 after the last)
  double plan_wall_ms = 0;  // wall time of that plan, through the backend
  // The way the robot moved to this view: its path's length when the plan gave one (a session
  // with a navigation map), else the straight line between the sensor positions.
  double travelled_m = 0;
  bool flew_path = false;
};

struct ReconstructionResult {
  std::vector<ReconstructionStep> steps;
  StopSuggestion stop;  // why the loop ended
};

class Reconstructor {
 public:
  // Moves the robot to the view, along `path` when the plan gave one (null for the initial view
  // and without a navigation map); a non-OK status ends the run with that status.
  using PositionFn = std::function<Status(const View&, const Path* path)>;
  // Senses at the current view. A scan without points or misses is not integrated.
  using SenseFn = std::function<StatusOr<Scan>(const View&)>;
  // Called after each step, once the next view is planned (progress reports); a non-OK status
  // ends the run with it.
  using StepFn = std::function<Status(const ReconstructionStep&)>;
  // The request for the plan after the given iteration (a request that changes: a new seed).
  using RequestFn = std::function<PlanRequest(std::uint32_t iteration)>;

  Reconstructor(ReconstructionBackend& backend, PositionFn position, SenseFn sense)
      : backend_(backend), position_(std::move(position)), sense_(std::move(sense)) {}
  // Views taken from each plan before the next (>= 1), in the plan's visiting order: with K > 1
  // the request's top_k should be at least K (a greedy set, say). Steps that take a view planned
  // earlier have no plan of their own (plan_ms 0).
  void set_views_per_plan(int views) { views_per_plan_ = views < 1 ? 1 : views; }

  // Runs until the stop policy says so; criteria.max_scans (>= 1) is the budget of views, the
  // initial one included. Each plan's current_state is the view the sensor is at; a request that
  // asks for paths gets the path to the view taken (views_per_plan 1: from where the robot is).
  StatusOr<ReconstructionResult> Run(const View& initial_view, const RequestFn& request_for,
                                     const StopCriteria& criteria, const StepFn& on_step = {},
                                     const StopCheck& stop = {});
  StatusOr<ReconstructionResult> Run(const View& initial_view, const PlanRequest& request,
                                     const StopCriteria& criteria, const StepFn& on_step = {},
                                     const StopCheck& stop = {}) {
    return Run(
        initial_view, [&request](std::uint32_t) { return request; }, criteria, on_step, stop);
  }

 private:
  ReconstructionBackend& backend_;
  PositionFn position_;
  SenseFn sense_;
  int views_per_plan_ = 1;
};

}  // namespace vantage
