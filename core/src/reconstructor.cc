#include "vantage/reconstructor.h"

namespace vantage {

const char* StopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::kNone:
      return "none";
    case StopReason::kIterationBudget:
      return "iteration_budget";
    case StopReason::kLowInformation:
      return "low_information";
    case StopReason::kNoFeasibleCandidate:
      return "no_feasible_candidate";
  }
  return "invalid";
}

StopReason SuggestStop(const PlanResult& plan, double first_best_score,
                       const StopCriteria& criteria) {
  if (plan.views.empty()) return StopReason::kNoFeasibleCandidate;
  const double best = plan.views.front().score;
  if (criteria.min_information > 0 && best < criteria.min_information) {
    return StopReason::kLowInformation;
  }
  if (criteria.min_relative_information > 0 && first_best_score > 0 &&
      best < criteria.min_relative_information * first_best_score) {
    return StopReason::kLowInformation;
  }
  return StopReason::kNone;
}

StatusOr<ReconstructionResult> Reconstructor::Run(const View& initial_view,
                                                  const PlanRequest& request,
                                                  const StopCriteria& criteria,
                                                  const StepFn& on_step, const StopCheck& stop) {
  if (criteria.max_iterations < 1) {
    return Status::InvalidArgument("max_iterations must be >= 1");
  }
  ReconstructionResult result;
  View view = initial_view;
  double expected_score = 0;
  std::optional<double> first_best_score;
  for (std::uint32_t iteration = 0;; ++iteration) {
    VANTAGE_RETURN_IF_ERROR(PollStop(stop));
    VANTAGE_RETURN_IF_ERROR(position_(view));
    StatusOr<Scan> scan = sense_(view);
    if (!scan.ok()) return scan.status();
    StatusOr<IntegrationStats> integrated =
        model_.Integrate(scan->points, scan->origin, sensor_.config().max_depth);
    if (!integrated.ok()) return integrated.status();

    ReconstructionStep step;
    step.iteration = iteration;
    step.view = view;
    step.expected_score = expected_score;
    step.points = scan->points.size();
    step.model = model_.Stats();

    StopReason reason = StopReason::kNone;
    std::optional<PlanResult> plan;
    if (iteration + 1 >= criteria.max_iterations) {
      reason = StopReason::kIterationBudget;
    } else {
      PlanRequest next = request;
      next.current_state = view.state;
      StatusOr<PlanResult> planned = planner_.Plan(model_, sensor_, robot_, next, stop);
      if (!planned.ok()) return planned.status();
      plan = std::move(*planned);
      step.plan_ms = plan->timings.total_ms;
      if (!plan->views.empty() && !first_best_score) first_best_score = plan->views[0].score;
      reason = SuggestStop(*plan, first_best_score.value_or(0.0), criteria);
    }
    if (on_step) on_step(step);
    result.steps.push_back(std::move(step));
    if (reason != StopReason::kNone) {
      result.stop_reason = reason;
      return result;
    }
    view = plan->views.front().view;
    expected_score = plan->views.front().score;
  }
}

}  // namespace vantage
