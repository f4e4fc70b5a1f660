// An order to visit a set of views with little motion (PlanResult::visiting_order): nearest
// neighbour from the start, then 2-opt. The planner calls it; it needs only the robot's motion
// costs between the views' states (ScoredView is planner.h's, which includes this header).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "vantage/robot.h"

namespace vantage {

struct ScoredView;  // vantage/planner.h

// The visiting order of `views` (see PlanResult) and its cost.
std::vector<std::uint32_t> VisitingOrder(const Robot& robot, const std::optional<RobotState>& start,
                                         const std::vector<ScoredView>& views, double* cost);

}  // namespace vantage
