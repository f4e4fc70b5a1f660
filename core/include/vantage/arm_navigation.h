// Safe motion for an arm: its links (the URDF's collision shapes, or capsules from each frame to
// the next) checked with FCL against one plan's navigation grid, and joint-space paths (OMPL)
// whose every state keeps the links clear.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_set>

#include "vantage/navigation.h"
#include "vantage/path.h"
#include "vantage/robot.h"
#include "vantage/status.h"

namespace vantage {

// The robot's links as collision geometry, made once per session: the URDF's boxes, spheres,
// cylinders and meshes (read with Assimp), and a capsule of `link_radius` from each frame to the
// next for a link the URDF gives no shape.
class LinkBody {
 public:
  // invalid_argument naming the link when a mesh cannot be read; failed_precondition for a robot
  // without links (Robot::Links).
  static StatusOr<std::shared_ptr<const LinkBody>> Make(std::shared_ptr<const Robot> robot,
                                                        double link_radius);
  ~LinkBody();

  const Robot& robot() const { return *robot_; }
  // No point of a link lies farther than this from the axis of a joint before it (m): a joint
  // move of dq rad moves no point more than reach() * |dq|.
  double reach() const { return reach_; }

  // The shapes checked: the URDF's and the stand-in capsules.
  std::size_t shape_count() const;

  struct Shapes;
  const Shapes& shapes() const { return *shapes_; }

 private:
  LinkBody() = default;
  std::shared_ptr<const Robot> robot_;
  double reach_ = 0;
  std::unique_ptr<Shapes> shapes_;
};

// One plan's collision world for an arm: the grid's obstacle cells (occupied, unknown under the
// strict policy but not the clearing sphere's, the ring about the box) as an FCL octree. Unknown
// cells the links hold at `start` count as free: the arm is there.
class LinkCollision {
 public:
  LinkCollision(const NavigationGrid& grid, std::shared_ptr<const LinkBody> body,
                const std::optional<RobotState>& start);
  ~LinkCollision();

  const NavigationGrid& grid() const { return *grid_; }
  const LinkBody& body() const { return *body_; }
  // The first link (its name) that touches an obstacle or the ring about the box at `state`;
  // empty when all are clear.
  std::optional<std::string> CollidingLink(const RobotState& state) const;
  // The smallest distance from a link to an obstacle at `state` (0 in collision).
  double Clearance(const RobotState& state) const;
  // The states from `from` to `to` (joint-space line) that are checked: no point of a link moves
  // more than half a voxel from one to the next; both ends included.
  std::vector<RobotState> Samples(const RobotState& from, const RobotState& to) const;
  // Every sample of the segment keeps the links clear.
  bool SegmentIsClear(const RobotState& from, const RobotState& to) const;
  // Adds the unknown cells whose centres the links hold at `state` to `cells` (their indices).
  void AddUnknownCells(const RobotState& state, std::unordered_set<std::uint32_t>* cells) const;

  struct World;

 private:
  const NavigationGrid* grid_;
  std::shared_ptr<const LinkBody> body_;
  std::unique_ptr<World> world_;
};

// A joint-space path for an arm from `start` to `goal` (states): the straight joint line when it
// is clear, else OMPL's RRTConnect (exact solutions only, simplified), every segment re-checked
// with LinkCollision::SegmentIsClear. Path::states holds the states, waypoints their sensor poses,
// length the robot's motion cost along them. failed_precondition when the start or the goal puts
// a link in an obstacle or is outside the joint limits (the message says which link);
// not_found when no path was found within options.time_limit_s; cancelled or deadline_exceeded as
// `stop` says.
StatusOr<Path> PlanJointPath(const LinkCollision& collision, const RobotState& start,
                             const RobotState& goal, const PathOptions& options = {},
                             const StopCheck& stop = {});

}  // namespace vantage
