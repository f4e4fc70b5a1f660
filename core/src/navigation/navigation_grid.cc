// A plan's snapshot of the navigation map: the class of each cell, which cells are obstacles for
// this query, and each cell's distance to the nearest obstacle (an exact Euclidean distance
// transform, Felzenszwalb and Huttenlocher's three separable passes).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "vantage/navigation.h"

namespace vantage {
namespace {

// Squared distances along one line: d[q] = min_p (q - p)^2 + f[p], by the lower envelope of the
// parabolas rooted at each p. v and z hold n and n + 1 entries.
void SquaredDistances1d(const double* f, int n, double* d, int* v, double* z) {
  const double infinity = std::numeric_limits<double>::infinity();
  const auto intersection = [&](int q, int p) {
    return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * q - 2.0 * p);
  };
  int k = 0;
  v[0] = 0;
  z[0] = -infinity;
  z[1] = infinity;
  for (int q = 1; q < n; ++q) {
    double s = intersection(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = intersection(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = infinity;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    d[q] = double(q - v[k]) * (q - v[k]) + f[v[k]];
  }
}

// The squared distance transform of `grid` in place, along each axis in turn.
void SquaredDistances3d(std::vector<double>& grid, const int dims[3],
                        const std::int64_t strides[3]) {
  const int longest = std::max({dims[0], dims[1], dims[2]});
  std::vector<double> line(longest), out(longest), z(longest + 1);
  std::vector<int> v(longest);
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    for (int j = 0; j < dims[b]; ++j) {
      for (int i = 0; i < dims[a]; ++i) {
        const std::int64_t base = i * strides[a] + j * strides[b];
        for (int q = 0; q < dims[axis]; ++q) line[q] = grid[base + q * strides[axis]];
        SquaredDistances1d(line.data(), dims[axis], out.data(), v.data(), z.data());
        for (int q = 0; q < dims[axis]; ++q) grid[base + q * strides[axis]] = out[q];
      }
    }
  }
}

}  // namespace

std::uint64_t NavigationGrid::BytesFor(const PartialModel& map) {
  // Class, clearance, the free flags and the transform's doubles; a distance field's distance,
  // parent and goal flags (the ring's cells too, a few percent more).
  const std::uint64_t cells = map.workspace_keys().VoxelCount() * 11 / 10;
  return cells * (1 + 4 + 1 + 8 + 4 + 4 + 1) + (std::uint64_t(1) << 20);
}

NavigationGrid::NavigationGrid(const PartialModel& map, const NavigationQuery& query)
    : query_(query), resolution_(map.resolution()), map_revision_(map.scans_integrated()) {
  const KeyBox& keys = map.workspace_keys();
  KeyBox padded = keys;
  for (int axis = 0; axis < 3; ++axis) {
    padded.min[axis] = static_cast<std::uint16_t>(keys.min[axis] - 1);
    padded.max[axis] = static_cast<std::uint16_t>(keys.max[axis] + 1);
    dims_[axis] = padded.max[axis] - padded.min[axis] + 1;
  }
  strides_[0] = 1;
  strides_[1] = dims_[0];
  strides_[2] = std::int64_t(dims_[0]) * dims_[1];
  origin_ = map.CenterOf(padded.min);
  box_ = map.WorkspaceBounds();
  const std::size_t cells = std::size_t(strides_[2]) * dims_[2];
  const OccupancyBand& band = map.config().band;
  class_.assign(cells, band.Classify(0.5));
  map.ForEachLeaf(padded, [&](const KeyBox& extent, float log_odds) {
    const VoxelClass voxel_class = band.Classify(1.0 / (1.0 + std::exp(-double(log_odds))));
    for (int z = extent.min[2]; z <= extent.max[2]; ++z) {
      for (int y = extent.min[1]; y <= extent.max[1]; ++y) {
        for (int x = extent.min[0]; x <= extent.max[0]; ++x) {
          class_[(x - padded.min[0]) + (y - padded.min[1]) * strides_[1] +
                 (z - padded.min[2]) * strides_[2]] = voxel_class;
        }
      }
    }
  });
  // A huge finite value rather than infinity: the envelope's intersections subtract them.
  std::vector<double> squared(cells);
  std::uint32_t index = 0;
  for (int z = 0; z < dims_[2]; ++z) {
    for (int y = 0; y < dims_[1]; ++y) {
      for (int x = 0; x < dims_[0]; ++x, ++index) {
        squared[index] = IsObstacleAt(index, x, y, z) ? 0.0 : 1e18;
      }
    }
  }
  SquaredDistances3d(squared, dims_, strides_);
  clearance_.resize(cells);
  free_.resize(cells);
  const double half_diagonal = 0.5 * std::sqrt(3.0) * resolution_;
  for (std::size_t cell = 0; cell < cells; ++cell) {
    clearance_[cell] = float(std::sqrt(squared[cell]) * resolution_);
    // Kept per cell: the shortest-path search asks it for every neighbour it looks at.
    free_[cell] = squared[cell] > 0 && clearance_[cell] - half_diagonal >= query_.body_radius;
  }
}

bool NavigationGrid::IsObstacle(std::uint32_t cell) const {
  const std::int64_t x = cell % strides_[1];
  const std::int64_t y = (cell / strides_[1]) % dims_[1];
  const std::int64_t z = cell / strides_[2];
  return IsObstacleAt(cell, x, y, z);
}

bool NavigationGrid::IsObstacleAt(std::uint32_t cell, std::int64_t x, std::int64_t y,
                                  std::int64_t z) const {
  // The ring around the box: the body stays inside.
  if (x == 0 || y == 0 || z == 0 || x == dims_[0] - 1 || y == dims_[1] - 1 || z == dims_[2] - 1) {
    return true;
  }
  switch (class_[cell]) {
    case VoxelClass::kOccupied:
      return true;
    case VoxelClass::kFree:
      return false;
    case VoxelClass::kUnknown:
      break;
  }
  if (query_.unknown == UnknownSpace::kFree) return false;
  const Vec3 centre = origin_ + resolution_ * Vec3(double(x), double(y), double(z));
  return !(query_.clearing_centre &&
           (centre - *query_.clearing_centre).norm() <= query_.clearing_radius);
}

std::optional<std::uint32_t> NavigationGrid::CellOf(const Vec3& position) const {
  std::int64_t cell = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double offset = std::floor((position[axis] - origin_[axis]) / resolution_ + 0.5);
    if (!(offset >= 0 && offset < dims_[axis])) return std::nullopt;
    cell += std::int64_t(offset) * strides_[axis];
  }
  return std::uint32_t(cell);
}

Vec3 NavigationGrid::CentreOf(std::uint32_t cell) const {
  const std::int64_t x = cell % strides_[1];
  const std::int64_t y = (cell / strides_[1]) % dims_[1];
  const std::int64_t z = cell / strides_[2];
  return origin_ + resolution_ * Vec3(double(x), double(y), double(z));
}

double NavigationGrid::Clearance(const Vec3& position) const {
  if (!box_.Contains(position)) return 0;
  const std::optional<std::uint32_t> cell = CellOf(position);
  if (!cell) return 0;
  // From the cell centre to the nearest obstacle centre, less the way from the position to its
  // centre and the obstacle cell's half diagonal (its surface may lie anywhere inside it).
  const double bound =
      clearance_[*cell] - (position - CentreOf(*cell)).norm() - 0.5 * std::sqrt(3.0) * resolution_;
  return std::max(0.0, bound);
}

bool NavigationGrid::CellIsFree(std::uint32_t cell) const { return free_[cell] != 0; }

void NavigationGrid::ForEachObstacle(
    const std::function<void(std::uint32_t index, const Vec3& centre, VoxelClass)>& fn) const {
  for (std::uint32_t cell = 0; cell < class_.size(); ++cell) {
    if (IsObstacle(cell)) fn(cell, CentreOf(cell), class_[cell]);
  }
}

std::optional<NavigationGrid::CellInfo> NavigationGrid::CellAt(const Vec3& position) const {
  const std::optional<std::uint32_t> cell = CellOf(position);
  if (!cell) return std::nullopt;
  return CellInfo{*cell, CentreOf(*cell), class_[*cell], IsObstacle(*cell)};
}

Reachability NavigationGrid::Classify(const Vec3& position) const {
  if (!box_.Contains(position)) return Reachability::kOutsideMap;
  const std::optional<std::uint32_t> cell = CellOf(position);
  if (!cell) return Reachability::kOutsideMap;
  if (class_[*cell] == VoxelClass::kOccupied) return Reachability::kOccupied;
  if (IsObstacle(*cell)) return Reachability::kUnknown;
  if (Clearance(position) < query_.body_radius) return Reachability::kTooClose;
  return Reachability::kReachable;
}

namespace {

// Points from `from` to `to` at most half a voxel apart, both ends included.
template <typename Fn>
void ForEachSample(const Vec3& from, const Vec3& to, double resolution, Fn&& fn) {
  const double length = (to - from).norm();
  const int steps = std::max(1, int(std::ceil(length / (0.5 * resolution))));
  for (int i = 0; i <= steps; ++i) {
    if (!fn(from + (to - from) * (double(i) / steps))) return;
  }
}

}  // namespace

bool NavigationGrid::SegmentIsFree(const Vec3& from, const Vec3& to) const {
  bool free = true;
  ForEachSample(from, to, resolution_, [&](const Vec3& point) { return free = IsFree(point); });
  return free;
}

double NavigationGrid::SegmentClearance(const Vec3& from, const Vec3& to) const {
  double least = std::numeric_limits<double>::infinity();
  ForEachSample(from, to, resolution_, [&](const Vec3& point) {
    least = std::min(least, Clearance(point));
    return true;
  });
  return least;
}

std::uint64_t NavigationGrid::UnknownVoxelsAlong(const Vec3& from, const Vec3& to) const {
  std::uint64_t count = 0;
  std::optional<std::uint32_t> last;
  ForEachSample(from, to, resolution_, [&](const Vec3& point) {
    const std::optional<std::uint32_t> cell = CellOf(point);
    if (cell && cell != last && class_[*cell] == VoxelClass::kUnknown) ++count;
    last = cell;
    return true;
  });
  return count;
}

}  // namespace vantage
