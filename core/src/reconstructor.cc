#include "vantage/reconstructor.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <optional>

namespace vantage {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

StatusOr<ReconstructionResult> Reconstructor::Run(const View& initial_view,
                                                  const RequestFn& request_for,
                                                  const StopCriteria& criteria,
                                                  const StepFn& on_step, const StopCheck& stop) {
  if (criteria.max_scans < 1) {
    return Status::InvalidArgument("max_scans must be >= 1: the loop needs a budget");
  }
  VANTAGE_RETURN_IF_ERROR(ValidateStopCriteria(criteria));
  ReconstructionResult result;
  View view = initial_view;
  double expected_score = 0;
  // The way to `view`, when the plan gave one (a plain Path and a flag: GCC 12 warns, wrongly, of
  // an uninitialised std::optional<Path> moved into).
  Path path;
  bool has_path = false;
  double travelled = 0;                  // the way to `view`
  std::deque<ScoredView> planned_views;  // views of the last plan still to take
  for (std::uint32_t iteration = 0;; ++iteration) {
    VANTAGE_RETURN_IF_ERROR(PollStop(stop));
    VANTAGE_RETURN_IF_ERROR(position_(view, has_path ? &path : nullptr));
    ReconstructionStep step;
    step.iteration = iteration;
    step.view = view;
    step.expected_score = expected_score;
    step.travelled_m = travelled;
    step.flew_path = has_path;
    Clock::time_point phase = Clock::now();
    StatusOr<Scan> scan = sense_(view);
    if (!scan.ok()) return scan.status();
    step.sense_ms = MillisecondsSince(phase);
    step.points = scan->points.size();
    phase = Clock::now();
    if (!scan->points.empty() || !scan->misses.empty()) {
      StatusOr<IntegrationStats> integrated = backend_.Integrate(*scan);
      if (!integrated.ok()) return integrated.status();
      step.integration = *integrated;
    }
    step.integrate_ms = MillisecondsSince(phase);

    StopSuggestion suggestion;
    std::optional<PlannedViews> planned;
    if (StopTracker::BudgetSpent(iteration + 1, criteria)) {
      suggestion.reason = StopReason::kMaxScans;
      suggestion.detail = std::to_string(iteration + 1) + " views taken, the budget is " +
                          std::to_string(criteria.max_scans);
    } else if (!planned_views.empty()) {
      // The last plan's set is not all taken yet.
    } else {
      PlanRequest request = request_for(iteration);
      request.current_state = view.state;
      phase = Clock::now();
      // The backend's own count of scans is not the budget here: the loop counts its views.
      StopCriteria plan_criteria = criteria;
      plan_criteria.max_scans = 0;
      StatusOr<PlannedViews> plan = backend_.Plan(request, plan_criteria);
      if (!plan.ok()) return plan.status();
      step.plan_wall_ms = MillisecondsSince(phase);
      step.plan_ms = plan->plan.timings.total_ms;
      suggestion = plan->stop;
      planned = std::move(*plan);
      // The plan's first views_per_plan views by its visiting order (its ranking without one).
      const PlanResult& set = planned->plan;
      const std::size_t take = std::min(set.views.size(), std::size_t(views_per_plan_));
      std::vector<std::uint32_t> order = set.visiting_order;
      if (order.size() != set.views.size()) {
        order.resize(set.views.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = std::uint32_t(i);
      }
      if (take < set.views.size()) {
        // Only the set's best `take` views are taken: visited in the order's sequence.
        std::vector<std::uint32_t> kept;
        for (std::uint32_t index : order) {
          if (index < take) kept.push_back(index);
        }
        order = std::move(kept);
      }
      // A view where the sensor already is would add nothing: the set's others go first.
      for (std::uint32_t index : order) {
        const Pose& pose = set.views[index].view.sensor_pose;
        const bool here = (pose.translation() - view.sensor_pose.translation()).norm() < 1e-6 &&
                          pose.linear().col(2).dot(view.sensor_pose.linear().col(2)) > 1 - 1e-9;
        if (!here || take == 1) planned_views.push_back(set.views[index]);
      }
      if (planned_views.empty() && !order.empty()) {
        planned_views.push_back(set.views[order.front()]);
      }
    }
    if (on_step) VANTAGE_RETURN_IF_ERROR(on_step(step));
    result.steps.push_back(std::move(step));
    if (suggestion.stop()) {
      result.stop = std::move(suggestion);
      return result;
    }
    if (planned_views.empty()) {
      const std::size_t unreachable = planned ? planned->plan.unreachable.size() : 0;
      if (unreachable > 0) {
        // Not a broken invariant: the robot cannot get to any candidate from where it is.
        return Status::FailedPrecondition(
            "every candidate of the plan is unreachable (" + std::to_string(unreachable) +
            ", the first " + ReachabilityName(planned->plan.unreachable.front().reachability) +
            "): more candidates, a larger navigation.clearing_radius or the optimistic policy");
      }
      return Status::Internal("a plan that does not suggest stopping returned no view");
    }
    const Vec3 from = view.sensor_pose.translation();
    // A set's later views start where the first ends, not where its path does: no path for them.
    const bool first_of_plan = planned.has_value();
    view = planned_views.front().view;
    expected_score = planned_views.front().score;
    has_path = first_of_plan && planned_views.front().path.has_value();
    if (has_path) path = std::move(*planned_views.front().path);
    travelled = has_path ? path.length : (view.sensor_pose.translation() - from).norm();
    planned_views.pop_front();
  }
}

}  // namespace vantage
