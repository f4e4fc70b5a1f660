// Shortest paths over the navigation grid: Dijkstra from the robot's position over the cells a
// body may take, 26 neighbours, stopped once every goal is settled. One pass costs every candidate
// of a plan.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "vantage/navigation.h"

namespace vantage {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr float kUnreached = std::numeric_limits<float>::infinity();

}  // namespace

StatusOr<std::optional<DistanceField>> NavigationGrid::DistancesFrom(const Vec3& start,
                                                                     const std::vector<Vec3>& goals,
                                                                     const StopCheck& stop) const {
  if (!IsFree(start)) return std::optional<DistanceField>();
  DistanceField field(*this);
  field.start_ = start;
  const std::size_t cells = class_.size();
  field.distance_.assign(cells, kUnreached);
  field.parent_.assign(cells, kNone);
  const std::uint32_t source = *CellOf(start);
  field.distance_[source] = float((start - CentreOf(source)).norm());

  std::vector<std::uint8_t> is_goal(cells, 0);
  std::size_t remaining = 0;
  for (const Vec3& goal : goals) {
    const std::optional<std::uint32_t> cell = CellOf(goal);
    if (!cell || !CellIsFree(*cell) || is_goal[*cell]) continue;
    is_goal[*cell] = 1;
    ++remaining;
  }
  // The 26 neighbours' index offsets and step lengths.
  std::array<std::int64_t, 26> offsets;
  std::array<float, 26> steps;
  int n = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        offsets[n] = dx * strides_[0] + dy * strides_[1] + dz * strides_[2];
        steps[n] = float(resolution_ * std::sqrt(double(dx * dx + dy * dy + dz * dz)));
        ++n;
      }
    }
  }
  const double deep_clearance =
      query_.body_radius + 0.5 * std::sqrt(3.0) * resolution_ + 2 * std::sqrt(3.0) * resolution_;
  const auto deep = [&](std::uint32_t cell) { return clearance_[cell] >= deep_clearance; };
  using Entry = std::pair<float, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  queue.push({field.distance_[source], source});
  std::uint64_t popped = 0;
  while (!queue.empty() && remaining > 0) {
    const auto [distance, cell] = queue.top();
    queue.pop();
    if (distance > field.distance_[cell]) continue;  // a stale entry
    if (++popped % 65536 == 0) VANTAGE_RETURN_IF_ERROR(PollStop(stop));
    if (is_goal[cell]) {
      is_goal[cell] = 0;
      --remaining;
    }
    // Free cells are never on the ring, so every neighbour of one is inside the grid.
    for (int i = 0; i < 26; ++i) {
      const auto next = std::uint32_t(std::int64_t(cell) + offsets[i]);
      const float through = distance + steps[i];
      if (through >= field.distance_[next] || !CellIsFree(next)) continue;
      // Between two free centres a step may still pass nearer a corner than either end: the step
      // itself is checked as a path's segments are, so that every grid path can be flown. From a
      // deep cell no step can fail: a point p of it lies within 1.5 voxel diagonals of the cell's
      // centre, p's cell's clearance is at least this one's less that, and the bound takes one
      // more half diagonal off.
      if (!deep(cell) && !SegmentIsFree(CentreOf(cell), CentreOf(next))) continue;
      field.distance_[next] = through;
      field.parent_[next] = cell;
      queue.push({through, next});
    }
  }
  return std::optional<DistanceField>(std::move(field));
}

std::optional<double> DistanceField::PathLength(const Vec3& goal) const {
  if (!grid_->IsFree(goal)) return std::nullopt;
  if (grid_->SegmentIsFree(start_, goal)) return (goal - start_).norm();
  const std::uint32_t cell = *grid_->CellOf(goal);
  if (distance_[cell] == kUnreached) return std::nullopt;
  return double(distance_[cell]) + (goal - grid_->CentreOf(cell)).norm();
}

std::vector<Vec3> DistanceField::GridPath(const Vec3& goal) const {
  if (!grid_->IsFree(goal)) return {};
  std::uint32_t cell = *grid_->CellOf(goal);
  if (distance_[cell] == kUnreached) return {};
  std::vector<Vec3> points{goal};
  for (; parent_[cell] != kNone; cell = parent_[cell]) points.push_back(grid_->CentreOf(cell));
  points.push_back(grid_->CentreOf(cell));
  points.push_back(start_);
  std::reverse(points.begin(), points.end());
  return points;
}

}  // namespace vantage
