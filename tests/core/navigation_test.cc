// Known answers for the navigation grid and the paths: a wall between start and goal, blocks of
// occupied and unknown space, the clearing radius and the optimistic policy. Every path is checked
// again against the analytic scene, not only against the grid that planned it.
#include "vantage/navigation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "scenes.h"
#include "vantage/path.h"

namespace vantage {
namespace {

using test::FillBox;
using test::MakeModel;

constexpr double kResolution = 0.05;
constexpr double kBody = 0.2;
const Box kArena{Vec3(-2, -2, -1), Vec3(2, 2, 1)};
// A wall across the x = 0 plane, the arena's full height: the way round is past y = +-1.
const Box kWall{Vec3(-0.1, -1, -1), Vec3(0.1, 1, 1)};

double DistanceToBox(const Vec3& p, const Box& box) {
  return (p - p.cwiseMax(box.min).cwiseMin(box.max)).norm();
}

PartialModel KnownArena(bool wall) {
  PartialModel map = MakeModel(kResolution, kArena);
  FillBox(map, kArena, 0.2);
  if (wall) FillBox(map, kWall, 0.9);
  return map;
}

NavigationQuery Query(UnknownSpace unknown = UnknownSpace::kObstacle) {
  NavigationQuery query;
  query.body_radius = kBody;
  query.unknown = unknown;
  return query;
}

// Every point of the path, 1 cm apart, keeps the body clear of the wall (the truth, not the grid).
void ExpectClearOfWall(const Path& path) {
  ASSERT_GE(path.waypoints.size(), 2u);
  for (std::size_t i = 1; i < path.waypoints.size(); ++i) {
    const Vec3 a = path.waypoints[i - 1].translation(), b = path.waypoints[i].translation();
    const int steps = std::max(1, int((b - a).norm() / 0.01));
    for (int s = 0; s <= steps; ++s) {
      const Vec3 p = a + (b - a) * (double(s) / steps);
      ASSERT_GE(DistanceToBox(p, kWall), kBody) << "at " << p.transpose();
    }
  }
}

TEST(NavigationGrid, ClearanceIsALowerBoundWithinAVoxelDiagonal) {
  const PartialModel map = KnownArena(/*wall=*/true);
  const NavigationGrid grid(map, Query());
  std::mt19937 random(7);
  std::uniform_real_distribution<double> x(-1.5, 1.5), y(-1.5, 1.5), z(-0.3, 0.3);
  for (int i = 0; i < 500; ++i) {
    const Vec3 p(x(random), y(random), z(random));
    // The nearest obstacle is the wall or the box's faces (its outside).
    const double truth = std::min({DistanceToBox(p, kWall), p.x() + 2, 2 - p.x(), p.y() + 2,
                                   2 - p.y(), p.z() + 1, 1 - p.z()});
    if (truth <= 0) continue;
    EXPECT_LE(grid.Clearance(p), truth + 1e-9) << p.transpose();
    EXPECT_GE(grid.Clearance(p), truth - 2 * std::sqrt(3.0) * kResolution) << p.transpose();
  }
}

TEST(NavigationGrid, ClassifiesWhyAPositionIsNotFree) {
  PartialModel map = KnownArena(/*wall=*/true);
  const Box pocket{Vec3(1.0, -1.5, -0.5), Vec3(1.5, -1.0, 0.5)};
  FillBox(map, pocket, 0.5);  // unknown again
  const NavigationGrid grid(map, Query());
  EXPECT_EQ(grid.Classify(Vec3(-1, 0, 0)), Reachability::kReachable);
  EXPECT_EQ(grid.Classify(Vec3(0, 0, 0)), Reachability::kOccupied);
  EXPECT_EQ(grid.Classify(Vec3(0.2, 0, 0)), Reachability::kTooClose);
  EXPECT_EQ(grid.Classify(Vec3(1.25, -1.25, 0)), Reachability::kUnknown);
  EXPECT_EQ(grid.Classify(Vec3(3, 0, 0)), Reachability::kOutsideMap);
  // The optimistic policy flies through the pocket.
  const NavigationGrid optimistic(map, Query(UnknownSpace::kFree));
  EXPECT_EQ(optimistic.Classify(Vec3(1.25, -1.25, 0)), Reachability::kReachable);
}

TEST(Paths, AFreeLineIsFlownStraight) {
  const PartialModel map = KnownArena(/*wall=*/false);
  const NavigationGrid grid(map, Query());
  const Pose start = MakePose(Vec3(-1, 0, 0), Eigen::Quaterniond::Identity());
  const Pose goal =
      MakePose(Vec3(1, 0.5, 0), Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Vec3::UnitZ())));
  const StatusOr<Path> path = PlanPath(grid, start, goal);
  ASSERT_TRUE(path.ok()) << path.status().message();
  EXPECT_EQ(path->planner, "straight");
  ASSERT_EQ(path->waypoints.size(), 2u);
  EXPECT_NEAR(path->length, std::sqrt(4.25), 1e-9);
  EXPECT_TRUE(path->waypoints.back().isApprox(goal));
  EXPECT_EQ(path->unknown_voxels, 0u);
  EXPECT_GE(path->min_clearance, kBody);
}

TEST(Paths, AWallBetweenStartAndGoalIsGoneRoundAtAComputableLength) {
  const PartialModel map = KnownArena(/*wall=*/true);
  const NavigationGrid grid(map, Query());
  const Pose start = MakePose(Vec3(-1, 0, 0), Eigen::Quaterniond::Identity());
  const Pose goal =
      MakePose(Vec3(1, 0, 0), Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ())));
  // No path is shorter than the one past the wall's corners; the body's radius and the grid's
  // voxel diagonal of caution push it out by at most r + 2 voxel diagonals.
  const double shortest = 2 * std::hypot(0.9, 1.0) + 0.2;
  const double margin = kBody + 2 * std::sqrt(3.0) * kResolution;
  const double detour = 2 * std::hypot(0.9, 1.0 + margin) + 0.2;
  for (const PathPlanner planner : {PathPlanner::kRrtConnect, PathPlanner::kGrid}) {
    SCOPED_TRACE(PathPlannerName(planner));
    PathOptions options;
    options.planner = planner;
    options.time_limit_s = 5;  // RRTConnect solves this in milliseconds; the limit is a safety net
    const StatusOr<Path> path = PlanPath(grid, start, goal, options);
    ASSERT_TRUE(path.ok()) << path.status().message();
    if (planner == PathPlanner::kGrid) {
      EXPECT_EQ(path->planner, "grid");
    }
    EXPECT_GE(path->length, shortest);
    EXPECT_LE(path->length, 1.1 * detour);
    EXPECT_GE(path->min_clearance, kBody);
    ExpectClearOfWall(*path);
    for (std::size_t i = 1; i < path->waypoints.size(); ++i) {
      EXPECT_TRUE(grid.SegmentIsFree(path->waypoints[i - 1].translation(),
                                     path->waypoints[i].translation()));
    }
    EXPECT_TRUE(path->waypoints.front().isApprox(start));
    EXPECT_TRUE(path->waypoints.back().isApprox(goal));
  }
}

TEST(Paths, GoalsAndStartsThatAreNotFreeAreRefusedWithTheirReason) {
  PartialModel map = KnownArena(/*wall=*/true);
  FillBox(map, Box{Vec3(1.0, -1.5, -0.5), Vec3(1.5, -1.0, 0.5)}, 0.5);
  const NavigationGrid grid(map, Query());
  const Pose free = MakePose(Vec3(-1, 0, 0), Eigen::Quaterniond::Identity());
  const auto at = [](const Vec3& p) { return MakePose(p, Eigen::Quaterniond::Identity()); };
  const StatusOr<Path> occupied = PlanPath(grid, free, at(Vec3(0, 0.5, 0)));
  EXPECT_EQ(occupied.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(occupied.status().message().find("the goal"), std::string::npos);
  EXPECT_NE(occupied.status().message().find("occupied"), std::string::npos);
  const StatusOr<Path> unknown = PlanPath(grid, free, at(Vec3(1.25, -1.25, 0)));
  EXPECT_EQ(unknown.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(unknown.status().message().find("unknown"), std::string::npos);
  const StatusOr<Path> close = PlanPath(grid, free, at(Vec3(0.25, 0, 0)));
  EXPECT_EQ(close.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(close.status().message().find("body radius"), std::string::npos);
  const StatusOr<Path> start = PlanPath(grid, at(Vec3(-0.15, 0, 0)), free);
  EXPECT_EQ(start.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(start.status().message().find("the start"), std::string::npos);
}

TEST(Paths, AGoalSealedOffFromTheStartHasNoPath) {
  PartialModel map = KnownArena(/*wall=*/false);
  // A closed shell of occupied voxels round a free room.
  FillBox(map, Box{Vec3(0.5, -0.8, -0.8), Vec3(1.7, 0.8, 0.8)}, 0.9);
  FillBox(map, Box{Vec3(0.6, -0.7, -0.7), Vec3(1.6, 0.7, 0.7)}, 0.2);
  const NavigationGrid grid(map, Query());
  ASSERT_TRUE(grid.IsFree(Vec3(1.1, 0, 0)));
  const StatusOr<Path> path =
      PlanPath(grid, MakePose(Vec3(-1, 0, 0), Eigen::Quaterniond::Identity()),
               MakePose(Vec3(1.1, 0, 0), Eigen::Quaterniond::Identity()));
  EXPECT_EQ(path.status().code(), StatusCode::kNotFound);
  EXPECT_NE(path.status().message().find("not connected"), std::string::npos);
}

TEST(Paths, AStartInUnknownSpacePlansWithinTheClearingRadius) {
  PartialModel map = KnownArena(/*wall=*/false);
  const Vec3 start(-1, 0, 0);
  FillBox(map, Box{Vec3(-1.4, -0.4, -0.4), Vec3(-0.6, 0.4, 0.4)}, 0.5);  // nobody has seen it
  const Pose from = MakePose(start, Eigen::Quaterniond::Identity());
  const Pose to = MakePose(Vec3(1, 0, 0), Eigen::Quaterniond::Identity());
  const NavigationGrid stuck(map, Query());
  EXPECT_EQ(PlanPath(stuck, from, to).status().code(), StatusCode::kFailedPrecondition);
  NavigationQuery query = Query();
  query.clearing_centre = start;
  query.clearing_radius = 0.5;
  const NavigationGrid cleared(map, query);
  const StatusOr<Path> path = PlanPath(cleared, from, to);
  ASSERT_TRUE(path.ok()) << path.status().message();
  EXPECT_NEAR(path->length, 2.0, 1e-9);
  EXPECT_GT(path->unknown_voxels, 0u);  // the clearing sphere is still unknown, and it says so
}

TEST(Paths, TheOptimisticPolicyCrossesUnknownAndCountsIt) {
  PartialModel map = KnownArena(/*wall=*/false);
  FillBox(map, Box{Vec3(-0.5, -2, -1), Vec3(0.5, 2, 1)}, 0.5);  // an unseen slab across the way
  const Pose from = MakePose(Vec3(-1, 0, 0), Eigen::Quaterniond::Identity());
  const Pose to = MakePose(Vec3(1, 0, 0), Eigen::Quaterniond::Identity());
  EXPECT_EQ(PlanPath(NavigationGrid(map, Query()), from, to).status().code(),
            StatusCode::kNotFound);
  const NavigationGrid optimistic(map, Query(UnknownSpace::kFree));
  const StatusOr<Path> path = PlanPath(optimistic, from, to);
  ASSERT_TRUE(path.ok()) << path.status().message();
  EXPECT_EQ(path->planner, "straight");
  EXPECT_EQ(path->unknown_voxels, 20u);  // 1 m of unknown at 5 cm
}

TEST(DistanceField, CostsEveryGoalInOnePass) {
  const PartialModel map = KnownArena(/*wall=*/true);
  const NavigationGrid grid(map, Query());
  const Vec3 start(-1, 0, 0);
  const std::vector<Vec3> goals{Vec3(-1, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(-1.5, -1.5, 0)};
  StatusOr<std::optional<DistanceField>> field = grid.DistancesFrom(start, goals);
  ASSERT_TRUE(field.ok());
  ASSERT_TRUE(field->has_value());
  EXPECT_NEAR((*field)->PathLength(goals[0]).value(), 1.0, 1e-9);  // straight
  const double around = (*field)->PathLength(goals[1]).value();
  EXPECT_GE(around, 2 * std::hypot(0.9, 1.0) + 0.2);
  // 26 neighbours are at most 1 / cos(22.5 deg / 2)-ish longer than the best path; well within 15
  // %.
  EXPECT_LE(around,
            1.15 * (2 * std::hypot(0.9, 1.0 + kBody + 2 * std::sqrt(3.0) * kResolution) + 0.2));
  EXPECT_FALSE((*field)->PathLength(goals[2]).has_value());  // inside the wall
  EXPECT_NEAR((*field)->PathLength(goals[3]).value(), std::hypot(0.5, 1.5), 1e-9);
  // Not free at all: no field.
  StatusOr<std::optional<DistanceField>> none = grid.DistancesFrom(Vec3(0, 0, 0), goals);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());
}

TEST(NavigationConfig, BadFieldsAreNamed) {
  const Box limits{Vec3(-3, -3, -3), Vec3(3, 3, 3)};
  NavigationConfig config;
  config.enabled = true;
  EXPECT_TRUE(ValidateNavigationConfig(config, 0.01, limits).ok());
  config.body_radius = -1;
  EXPECT_NE(ValidateNavigationConfig(config, 0.01, limits).message().find("navigation.body_radius"),
            std::string::npos);
  config = NavigationConfig{};
  config.enabled = true;
  config.resolution = 0.001;
  EXPECT_NE(ValidateNavigationConfig(config, 0.01, limits).message().find("cells"),
            std::string::npos);
  config.resolution = 0;
  config.box = Box{Vec3(1, 0, 0), Vec3(0, 1, 1)};
  EXPECT_NE(ValidateNavigationConfig(config, 0.01, limits).message().find("navigation.box"),
            std::string::npos);
  EXPECT_NEAR(NavigationResolution(NavigationConfig{}, 0.01), 0.04, 1e-12);
  EXPECT_EQ(UnknownSpaceFromName("optimistic").value(), UnknownSpace::kFree);
  EXPECT_NE(UnknownSpaceFromName("maybe").status().message().find("obstacle, free"),
            std::string::npos);
}

}  // namespace
}  // namespace vantage
