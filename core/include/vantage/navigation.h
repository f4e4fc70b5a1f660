// Where the robot may move: a session's navigation map (an occupancy octree of the volume the
// robot flies in, coarser than the object model and integrated from the same scans), the robot's
// body, and what unknown space counts as. NavigationGrid is one plan's snapshot of it: each cell's
// clearance to the nearest obstacle, which cells a body centre may take, and the length of the
// shortest path from the robot's position to every cell.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/geometry.h"
#include "vantage/partial_model.h"
#include "vantage/status.h"

namespace vantage {

// What unknown space is to the robot.
enum class UnknownSpace {
  kObstacle,  // strict (NBVP, FUEL, VPL): only known free space is flown, but see clearing_radius
  kFree,      // optimistic: unknown is flown through; paths report how much of it they cross
};
const char* UnknownSpaceName(UnknownSpace unknown);
StatusOr<UnknownSpace> UnknownSpaceFromName(const std::string& name);

struct NavigationConfig {
  bool enabled = false;
  // Edge of the navigation map's voxels (m); 0: four times the model's resolution.
  double resolution = 0;
  // The volume the robot moves in (its body stays inside); empty: the free flyer's
  // position_limits.
  std::optional<Box> box;
  // The robot's body: a sphere about the sensor's position (m).
  double body_radius = 0.25;
  // An arm: the radius of the capsule from each link's frame to the next's that stands for a link
  // without collision shapes (every link of a DH arm) (m).
  double link_radius = 0.05;
  UnknownSpace unknown = UnknownSpace::kObstacle;
  // Unknown space within this distance of the robot's current position counts as free, so that a
  // robot whose surroundings nobody has scanned yet can leave (m). A camera's frustum is narrow
  // near the camera: a body of radius r leaves it only where the frustum's inscribed radius
  // exceeds r, about r / tan(vertical fov / 2) away (0.6 m for r = 0.25 and 45 degrees).
  double clearing_radius = 1.0;
  // What one path may take to plan (s).
  double path_time_limit_s = 0.5;
};

// The navigation map's voxel edge (config.resolution or its default).
double NavigationResolution(const NavigationConfig& config, double model_resolution);
// The navigation box (config.box or the position limits).
Box NavigationBox(const NavigationConfig& config, const Box& position_limits);
// The most cells a navigation map's box may hold (a plan's snapshot is 12 bytes a cell).
inline constexpr std::uint64_t kMaxNavigationCells = std::uint64_t(8) << 20;

// OK or invalid_argument naming the field under "navigation.".
Status ValidateNavigationConfig(const NavigationConfig& config, double model_resolution,
                                const Box& position_limits);
// The navigation map's octree settings: the model's sensor model and band, the navigation box as
// its workspace, scans clipped to it.
PartialModelConfig NavigationModelConfig(const NavigationConfig& config,
                                         const PartialModelConfig& model,
                                         const Box& position_limits);

// Why a position is not one the robot's body may take, or a view it cannot get to.
enum class Reachability : std::uint8_t {
  kReachable = 0,
  kOutsideMap,   // outside the navigation box
  kOccupied,     // inside occupied space
  kUnknown,      // inside unknown space (strict policy)
  kTooClose,     // closer to an obstacle than the body allows
  kNoPath,       // free, but no path through free space leads there
  kInCollision,  // an arm: every state for the view puts a link in an obstacle
};
const char* ReachabilityName(Reachability reachability);

// The robot's body and the unknown policy of one plan or path.
struct NavigationQuery {
  double body_radius = 0.25;
  UnknownSpace unknown = UnknownSpace::kObstacle;
  // Unknown within clearing_radius of clearing_centre counts as free.
  std::optional<Vec3> clearing_centre;
  double clearing_radius = 1.0;
};

// The query of a session's settings: its body and policy (`unknown` overrides it), the clearing
// sphere about `clearing_centre` when there is one.
NavigationQuery MakeNavigationQuery(const NavigationConfig& config,
                                    std::optional<UnknownSpace> unknown,
                                    std::optional<Vec3> clearing_centre);

class DistanceField;

class NavigationGrid {
 public:
  // The snapshot of `map` (a navigation map: its workspace is the navigation box).
  NavigationGrid(const PartialModel& map, const NavigationQuery& query);
  // The bytes a snapshot of `map` and one distance field over it take, to reserve first.
  static std::uint64_t BytesFor(const PartialModel& map);

  const NavigationQuery& query() const { return query_; }
  double resolution() const { return resolution_; }
  // The scans the map held when the snapshot was taken.
  std::uint64_t map_revision() const { return map_revision_; }
  const Box& box() const { return box_; }

  // A lower bound of the distance from `position` to the nearest obstacle (occupied, unknown under
  // the strict policy outside the clearing sphere, or the outside of the box), within one voxel
  // diagonal of the true one; 0 outside the box.
  double Clearance(const Vec3& position) const;
  // kReachable when the body may be at `position`, else why not (never kNoPath).
  Reachability Classify(const Vec3& position) const;
  bool IsFree(const Vec3& position) const { return Classify(position) == Reachability::kReachable; }
  // Every point of the segment, checked at most half a voxel apart (both ends included).
  bool SegmentIsFree(const Vec3& from, const Vec3& to) const;
  // The smallest Clearance along the segment, sampled as SegmentIsFree does.
  double SegmentClearance(const Vec3& from, const Vec3& to) const;
  // Unknown voxels of the map the segment passes (sampled so), the clearing sphere's included:
  // what a path flies through without anybody having seen it.
  std::uint64_t UnknownVoxelsAlong(const Vec3& from, const Vec3& to) const;

  // Every cell that is an obstacle (occupied; unknown under the strict policy outside the clearing
  // sphere; the ring of cells about the box), by its centre and class: an arm's collision world.
  void ForEachObstacle(
      const std::function<void(std::uint32_t index, const Vec3& centre, VoxelClass)>& fn) const;
  // The cell holding `position`: its centre and class and whether it is an obstacle; empty
  // outside the grid (the box and its ring).
  struct CellInfo {
    std::uint32_t index;  // the cell's own number in the grid
    Vec3 centre;
    VoxelClass voxel_class;
    bool obstacle;
  };
  std::optional<CellInfo> CellAt(const Vec3& position) const;

  // The shortest paths from `start` over the cells a body may take (26 neighbours), until every
  // cell of `goals` is settled; empty if the start itself is not free. Cancelled or past its
  // deadline as `stop` says.
  StatusOr<std::optional<DistanceField>> DistancesFrom(const Vec3& start,
                                                       const std::vector<Vec3>& goals,
                                                       const StopCheck& stop = {}) const;

 private:
  friend class DistanceField;
  std::optional<std::uint32_t> CellOf(const Vec3& position) const;
  Vec3 CentreOf(std::uint32_t cell) const;
  bool CellIsFree(std::uint32_t cell) const;
  bool IsObstacle(std::uint32_t cell) const;
  // IsObstacle of the cell at (x, y, z), index `cell`, without dividing the index back.
  bool IsObstacleAt(std::uint32_t cell, std::int64_t x, std::int64_t y, std::int64_t z) const;

  NavigationQuery query_;
  double resolution_ = 0;
  std::uint64_t map_revision_ = 0;
  Vec3 origin_ = Vec3::Zero();  // the centre of cell 0 (the ring's corner)
  Box box_;
  int dims_[3] = {0, 0, 0};
  std::int64_t strides_[3] = {0, 0, 0};
  std::vector<VoxelClass> class_;   // the map's class of each cell (the ring: unknown)
  std::vector<float> clearance_;    // metres from the cell centre to the nearest obstacle centre
  std::vector<std::uint8_t> free_;  // a body centred on the cell's centre is clear (CellIsFree)
};

// Shortest path lengths from one start over a NavigationGrid (which must outlive it).
class DistanceField {
 public:
  // The length of the shortest path to `goal`: the straight segment when it is free, else along
  // the cells; empty when no path leads there (or the goal is not free).
  std::optional<double> PathLength(const Vec3& goal) const;
  // The shortest grid path to `goal` as points, start and goal included; empty when none.
  std::vector<Vec3> GridPath(const Vec3& goal) const;
  const Vec3& start() const { return start_; }

 private:
  friend class NavigationGrid;
  explicit DistanceField(const NavigationGrid& grid) : grid_(&grid) {}

  const NavigationGrid* grid_;
  Vec3 start_ = Vec3::Zero();
  std::vector<float> distance_;  // metres from the start; infinity: not reached
  std::vector<std::uint32_t> parent_;
};

}  // namespace vantage
