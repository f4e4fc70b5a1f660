// What the flying body's and the arm's paths share: shortening a path by straight segments, and
// checking every segment of one. `clear(a, b)` says whether the segment from a to b is clear.
#pragma once

#include <cstddef>
#include <vector>

namespace vantage::internal {

template <typename Point, typename Clear>
bool AllSegmentsClear(const std::vector<Point>& points, const Clear& clear) {
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (!clear(points[i - 1], points[i])) return false;
  }
  return !points.empty();
}

// From each point, the farthest later one a clear segment reaches.
template <typename Point, typename Clear>
std::vector<Point> Shortcut(const std::vector<Point>& points, const Clear& clear) {
  if (points.size() < 3) return points;
  std::vector<Point> shortened{points.front()};
  std::size_t from = 0;
  while (from + 1 < points.size()) {
    std::size_t to = from + 1;
    for (std::size_t next = points.size() - 1; next > from + 1; --next) {
      if (clear(points[from], points[next])) {
        to = next;
        break;
      }
    }
    shortened.push_back(points[to]);
    from = to;
  }
  return shortened;
}

}  // namespace vantage::internal
