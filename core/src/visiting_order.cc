// An order to visit a set of views with little motion: nearest neighbour from the start, then
// 2-opt (reversing a stretch of the path wherever that shortens it) until nothing improves.
#include "vantage/visiting_order.h"

#include <algorithm>

#include "vantage/planner.h"  // ScoredView

namespace vantage {

std::vector<std::uint32_t> VisitingOrder(const Robot& robot, const std::optional<RobotState>& start,
                                         const std::vector<ScoredView>& views, double* cost) {
  const std::size_t n = views.size();
  std::vector<std::uint32_t> order;
  *cost = 0;
  if (n == 0) return order;
  // Costs between the views (and from the start, row n), once.
  std::vector<double> between(n * n, 0.0), from_start(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i != j) between[i * n + j] = robot.MotionCost(views[i].view.state, views[j].view.state);
    }
    if (start) from_start[i] = robot.MotionCost(*start, views[i].view.state);
  }
  auto edge = [&](std::size_t i, std::size_t j) { return between[i * n + j]; };
  // Nearest neighbour: from the start, or from the first (best) view without one.
  std::vector<bool> visited(n, false);
  std::size_t at = 0;
  if (start) {
    for (std::size_t i = 1; i < n; ++i) {
      if (from_start[i] < from_start[at]) at = i;
    }
  }
  order.push_back(std::uint32_t(at));
  visited[at] = true;
  while (order.size() < n) {
    std::size_t next = n;
    for (std::size_t j = 0; j < n; ++j) {
      if (!visited[j] && (next == n || edge(at, j) < edge(at, next))) next = j;
    }
    order.push_back(std::uint32_t(next));
    visited[next] = true;
    at = next;
  }
  // 2-opt on the open path (the start, when given, fixed before it).
  auto path_cost = [&](const std::vector<std::uint32_t>& path) {
    double total = start ? from_start[path[0]] : 0.0;
    for (std::size_t k = 1; k < path.size(); ++k) total += edge(path[k - 1], path[k]);
    return total;
  };
  double best = path_cost(order);
  // 2-opt costs n^2 paths a pass: beyond a few hundred views nearest neighbour alone.
  constexpr std::size_t kTwoOptViews = 200;
  for (bool improved = n <= kTwoOptViews; improved;) {
    improved = false;
    for (std::size_t i = start ? 0 : 1; i + 1 < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        std::vector<std::uint32_t> candidate = order;
        std::reverse(candidate.begin() + long(i), candidate.begin() + long(j) + 1);
        const double length = path_cost(candidate);
        if (length < best - 1e-12) {
          order = std::move(candidate);
          best = length;
          improved = true;
        }
      }
    }
  }
  *cost = best;
  return order;
}

}  // namespace vantage
