// An arm's links against one plan's navigation grid: FCL's shape-octree collision and distance,
// with the grid's obstacle cells (unknown included under the strict policy) as the octree.
#include <fcl/geometry/octree/octree.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "navigation/link_geometry.h"

namespace vantage {

using Item = LinkBody::Shapes::Item;

struct LinkCollision::World {
  std::shared_ptr<octomap::OcTree> tree;
  std::unique_ptr<fcl::CollisionObjectd> object;  // empty when the grid has no obstacle at all
};

namespace {

// Calls fn(cell) for every grid cell whose centre lies within `pad` of the item placed at `pose`.
template <typename Fn>
void ForEachCellIn(const NavigationGrid& grid, const Item& item, const Pose& pose, double pad,
                   Fn&& fn) {
  fcl::CollisionObjectd object(item.geometry, pose);
  const fcl::AABBd& box = object.getAABB();
  const double step = grid.resolution();
  const Vec3 high = box.max_ + Vec3::Constant(pad);
  // The walk goes over the cells' centres, so that a point is tested against the shape before
  // its cell is looked up; it starts at the centre of the cell holding the box's low corner.
  const Vec3 ring = Vec3::Constant(0.5 * step);
  const Vec3 low = (box.min_ - Vec3::Constant(pad))
                       .cwiseMax(grid.box().min - ring)
                       .cwiseMin(grid.box().max + ring);
  const std::optional<NavigationGrid::CellInfo> first = grid.CellAt(low);
  if (!first) return;
  const Pose inverse = pose.inverse();
  for (double z = first->centre.z(); z <= high.z(); z += step) {
    for (double y = first->centre.y(); y <= high.y(); y += step) {
      for (double x = first->centre.x(); x <= high.x(); x += step) {
        const Vec3 centre(x, y, z);
        if (!LinkBody::Shapes::Holds(item, inverse * centre, pad)) continue;
        const std::optional<NavigationGrid::CellInfo> cell = grid.CellAt(centre);
        if (cell) fn(*cell);
      }
    }
  }
}

}  // namespace

LinkCollision::LinkCollision(const NavigationGrid& grid, std::shared_ptr<const LinkBody> body,
                             const std::optional<RobotState>& start)
    : grid_(&grid), body_(std::move(body)), world_(std::make_unique<World>()) {
  // What the links hold at the start is the arm's own space (a camera on an arm sees its links;
  // its base stands on its table): those cells are not obstacles.
  std::unordered_set<std::uint32_t> held;
  const double half_diagonal = 0.5 * std::sqrt(3.0) * grid.resolution();
  if (start) {
    const std::vector<Pose> frames = body_->robot().LinkFrames(*start);
    for (const Item& item : body_->shapes().items) {
      ForEachCellIn(grid, item, LinkBody::Shapes::Place(item, frames), half_diagonal,
                    [&](const NavigationGrid::CellInfo& cell) { held.insert(cell.index); });
    }
  }
  world_->tree = std::make_shared<octomap::OcTree>(grid.resolution());
  bool any = false;
  grid.ForEachObstacle([&](std::uint32_t index, const Vec3& centre, VoxelClass) {
    if (held.count(index)) return;
    world_->tree->updateNode(
        octomap::point3d(float(centre.x()), float(centre.y()), float(centre.z())), true,
        /*lazy_eval=*/true);
    any = true;
  });
  if (!any) return;  // FCL cannot take an octree without a root
  world_->tree->updateInnerOccupancy();
  world_->object = std::make_unique<fcl::CollisionObjectd>(
      std::make_shared<fcl::OcTreed>(std::shared_ptr<const octomap::OcTree>(world_->tree)));
}

LinkCollision::~LinkCollision() = default;

std::optional<std::string> LinkCollision::CollidingLink(const RobotState& state) const {
  if (!world_->object) return std::nullopt;
  // The ring of cells about the box is among the obstacles: a link cannot leave the box without
  // touching it, for no point moves more than half a cell between two checked states.
  const std::vector<Pose> frames = body_->robot().LinkFrames(state);
  for (const Item& item : body_->shapes().items) {
    const fcl::CollisionObjectd object(item.geometry, LinkBody::Shapes::Place(item, frames));
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(&object, world_->object.get(), request, result);
    if (result.isCollision()) return item.link;
  }
  return std::nullopt;
}

double LinkCollision::Clearance(const RobotState& state) const {
  if (!world_->object) return std::numeric_limits<double>::infinity();
  const std::vector<Pose> frames = body_->robot().LinkFrames(state);
  double least = std::numeric_limits<double>::infinity();
  for (const Item& item : body_->shapes().items) {
    const fcl::CollisionObjectd object(item.geometry, LinkBody::Shapes::Place(item, frames));
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(&object, world_->object.get(), request, result);
    least = std::min(least, std::max(0.0, result.min_distance));
  }
  return least;
}

std::vector<RobotState> LinkCollision::Samples(const RobotState& from, const RobotState& to) const {
  const std::vector<StateVariable> variables = body_->robot().StateSpace();
  const std::vector<bool>& revolute = body_->robot().Links()->revolute;
  RobotState delta(from.size());
  double sweep = 0;  // how far a link point may move: reach * |dq| per turn, |dq| per slide
  for (std::size_t i = 0; i < from.size(); ++i) {
    delta[i] = to[i] - from[i];
    if (i < variables.size() && variables[i].wraps) delta[i] = std::remainder(delta[i], 2 * M_PI);
    sweep += std::abs(delta[i]) * (i < revolute.size() && !revolute[i] ? 1.0 : body_->reach());
  }
  const int steps = std::max(1, int(std::ceil(sweep / (0.5 * grid_->resolution()))));
  std::vector<RobotState> samples;
  samples.reserve(std::size_t(steps) + 1);
  for (int s = 0; s <= steps; ++s) {
    RobotState state = from;
    for (std::size_t i = 0; i < state.size(); ++i) state[i] += delta[i] * (double(s) / steps);
    samples.push_back(s == steps ? to : std::move(state));
  }
  return samples;
}

bool LinkCollision::SegmentIsClear(const RobotState& from, const RobotState& to) const {
  for (const RobotState& state : Samples(from, to)) {
    if (CollidingLink(state)) return false;
  }
  return true;
}

void LinkCollision::AddUnknownCells(const RobotState& state,
                                    std::unordered_set<std::uint32_t>* cells) const {
  const std::vector<Pose> frames = body_->robot().LinkFrames(state);
  for (const Item& item : body_->shapes().items) {
    ForEachCellIn(*grid_, item, LinkBody::Shapes::Place(item, frames), 0.0,
                  [&](const NavigationGrid::CellInfo& cell) {
                    if (cell.voxel_class == VoxelClass::kUnknown) {
                      cells->insert(cell.index);
                    }
                  });
  }
}

}  // namespace vantage
