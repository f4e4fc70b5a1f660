// Collision-free paths for a body that flies (a free flyer, a drone), planned in a session's
// navigation map: the straight segment when it is free, else a sampling planner (OMPL's
// RRTConnect) or the shortest grid path, shortened, every segment re-checked at half a voxel.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vantage/geometry.h"
#include "vantage/navigation.h"
#include "vantage/status.h"

namespace vantage {

struct Path {
  std::vector<Pose> waypoints;  // body poses (an arm's: sensor poses), start first and goal last
  double length = 0;            // metres along the waypoints (an arm's: its motion cost)
  double min_clearance = 0;     // the smallest clearance along it (a lower bound, m)
  // Unknown voxels it crosses: the optimistic policy's, and under the strict one only those
  // inside the clearing sphere.
  std::uint64_t unknown_voxels = 0;
  std::uint64_t map_revision = 0;  // the navigation map's scans when it was planned
  double planning_ms = 0;
  std::string planner;  // "straight", "rrt_connect" or "grid"
  // An arm's joint states, one per waypoint.
  std::vector<std::vector<double>> states;
};

enum class PathPlanner {
  // OMPL's RRTConnect, exact solutions only, simplified; the shortened grid path instead when
  // that is shorter (Path::planner says which was flown).
  kRrtConnect,
  kGrid,  // the shortest 26-neighbour grid path, shortened by straight segments
};
const char* PathPlannerName(PathPlanner planner);
StatusOr<PathPlanner> PathPlannerFromName(const std::string& name);

struct PathOptions {
  double time_limit_s = 0.5;
  PathPlanner planner = PathPlanner::kRrtConnect;
};

// failed_precondition saying why the body may not be at `position` ("the goal (x, y, z) is inside
// unknown space ..."), `what` naming the place; for a position grid.IsFree refuses.
Status NotFreeStatus(const NavigationGrid& grid, const std::string& what, const Vec3& position);

// A path from `start` to `goal` (body poses; orientations interpolated along the way by length).
// failed_precondition when the start or the goal is not free for the body (the message says which
// and why: in collision, occupied, unknown, too close, outside the box); not_found when no path
// through free space connects them or none was found within the time limit; cancelled or
// deadline_exceeded as `stop` says.
// `distances` (may be null): shortest paths from this start over this grid, computed with this
// goal among its goals (a plan's), which spares the path its own search.
StatusOr<Path> PlanPath(const NavigationGrid& grid, const Pose& start, const Pose& goal,
                        const PathOptions& options = {}, const StopCheck& stop = {},
                        const DistanceField* distances = nullptr);

}  // namespace vantage
