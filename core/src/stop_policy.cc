#include "vantage/stop_policy.h"

#include <cmath>
#include <sstream>

namespace vantage {

const char* StopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::kNone:
      return "none";
    case StopReason::kMaxScans:
      return "max_scans";
    case StopReason::kLowInformation:
      return "low_information";
    case StopReason::kNoFeasibleCandidate:
      return "no_feasible_candidate";
  }
  return "invalid";
}

Status ValidateStopCriteria(const StopCriteria& criteria) {
  if (!(criteria.min_information >= 0) || !std::isfinite(criteria.min_information)) {
    return Status::InvalidArgument("stop_criteria.min_information must be >= 0 and finite");
  }
  if (!(criteria.min_relative_information >= 0) ||
      !std::isfinite(criteria.min_relative_information)) {
    return Status::InvalidArgument(
        "stop_criteria.min_relative_information must be >= 0 and finite");
  }
  return Status::Ok();
}

StopTracker::StopTracker(const StopTracker& other) : first_best_score_(other.first_best_scores()) {}

StopTracker& StopTracker::operator=(const StopTracker& other) {
  if (this != &other) {
    std::map<std::string, double> scores = other.first_best_scores();
    std::lock_guard<std::mutex> lock(mutex_);
    first_best_score_ = std::move(scores);
  }
  return *this;
}

std::map<std::string, double> StopTracker::first_best_scores() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return first_best_score_;
}

StopSuggestion StopTracker::Suggest(const PlanResult& plan, const std::string& metric,
                                    std::uint64_t scans, const StopCriteria& criteria) {
  double first = 0;
  if (!plan.views.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    first = first_best_score_.emplace(metric, plan.views.front().score).first->second;
  }
  StopSuggestion suggestion;
  std::ostringstream detail;
  if (BudgetSpent(scans, criteria)) {
    suggestion.reason = StopReason::kMaxScans;
    detail << scans << " scans integrated, the budget is " << criteria.max_scans;
  } else if (plan.views.empty()) {
    suggestion.reason = StopReason::kNoFeasibleCandidate;
    detail << "none of " << plan.candidates << " candidates is feasible";
  } else {
    const double best = plan.views.front().score;
    if (!(best > 0)) {
      // No candidate expects to see anything new: a robot would fly to a view for nothing.
      suggestion.reason = StopReason::kLowInformation;
      detail << "no candidate expects to see anything new: ";
    } else if (criteria.min_information > 0 && best < criteria.min_information) {
      suggestion.reason = StopReason::kLowInformation;
    } else if (criteria.min_relative_information > 0 && first > 0 &&
               best < criteria.min_relative_information * first) {
      suggestion.reason = StopReason::kLowInformation;
    }
    detail << "best " << metric << " score " << best << ", the first was " << first;
  }
  suggestion.detail = detail.str();
  return suggestion;
}

}  // namespace vantage
