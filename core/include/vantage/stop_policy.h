// When to stop a reconstruction: one policy for the loop in this process and for the service's
// stop suggestion.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include "vantage/planner.h"

namespace vantage {

enum class StopReason {
  kNone,                 // go on
  kMaxScans,             // the budget of scans is spent
  kLowInformation,       // the NBV's expected information is below the threshold, or none
  kNoFeasibleCandidate,  // synthesis left nothing feasible
};
// "none", "max_scans", "low_information", "no_feasible_candidate".
const char* StopReasonName(StopReason reason);

struct StopCriteria {
  // Stop once the model holds this many scans (0 disables).
  std::uint64_t max_scans = 0;
  // Stop when the best score is below this (0 disables).
  double min_information = 0.0;
  // Stop when the best score is below this share of the first plan's best score with the same
  // metric (0 disables).
  double min_relative_information = 0.0;
};

// OK, or invalid_argument when a threshold is negative or not finite.
Status ValidateStopCriteria(const StopCriteria& criteria);

struct StopSuggestion {
  StopReason reason = StopReason::kNone;
  std::string detail;  // for people: the numbers behind the reason
  bool stop() const { return reason != StopReason::kNone; }
};

// The stop policy of one reconstruction (a session): it remembers each metric's first best score,
// which the relative criterion compares with. Thread-safe.
class StopTracker {
 public:
  StopTracker() = default;
  // With the first best scores of an earlier life (a restored session).
  explicit StopTracker(std::map<std::string, double> first_best_scores)
      : first_best_score_(std::move(first_best_scores)) {}
  StopTracker(const StopTracker& other);
  StopTracker& operator=(const StopTracker& other);

  // True once `scans` scans spend the budget.
  static bool BudgetSpent(std::uint64_t scans, const StopCriteria& criteria) {
    return criteria.max_scans > 0 && scans >= criteria.max_scans;
  }

  // The suggestion after `plan`, made with `metric` on a model of `scans` scans: the budget first,
  // then no feasible candidate, then too little information. The first plan with views for a
  // metric sets that metric's first best score.
  StopSuggestion Suggest(const PlanResult& plan, const std::string& metric, std::uint64_t scans,
                         const StopCriteria& criteria);

  // The first best score of each metric planned with so far.
  std::map<std::string, double> first_best_scores() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, double> first_best_score_;
};

}  // namespace vantage
