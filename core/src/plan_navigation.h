// The plan's navigation steps (plan_navigation.cc): the snapshot of the navigation map, the
// reachability and path length of every candidate in one pass, and the paths to the best views
// and along the visiting order. A flying robot's body is checked against the grid's clearance, an
// arm's links with FCL (arm_navigation.h).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "vantage/arm_navigation.h"
#include "vantage/navigation.h"
#include "vantage/planner.h"
#include "vantage/robot.h"
#include "vantage/status.h"

namespace vantage::internal {

struct PlanNavigation {
  std::unique_ptr<NavigationGrid> grid;
  std::optional<Pose> start;  // a flying robot's body now (with current_state)
  std::optional<DistanceField> field;
  std::unique_ptr<LinkCollision> links;  // an arm's (PlanRequest::link_body)
};

// The request's navigation fields on their own: invalid_argument naming the field.
Status ValidateNavigationRequest(const PlanRequest& request);
// Empty when the request has no navigation map. failed_precondition when a flying robot's current
// position is one its body may not take; invalid_argument for an arm's plan without its state.
StatusOr<std::optional<PlanNavigation>> PrepareNavigation(const Robot& robot,
                                                          const PlanRequest& request,
                                                          const StopCheck& stop);
// Sorts out the candidates the body cannot take or reach: moved to `unreachable` with their
// reason (or flagged and kept, with include_unreachable). With a start, each reachable flying
// view's motion cost is the path length plus the robot's cost of turning. An arm's candidate whose
// links collide takes another inverse kinematics solution whose links are clear, if there is one.
Status CostByPaths(PlanNavigation& navigation, const Robot& robot, const PlanRequest& request,
                   const StopCheck& stop, std::vector<ScoredView>* views,
                   std::vector<ScoredView>* unreachable);
// Paths to the first request.paths reachable views, and along the visiting order when asked; a
// view whose path is not found says why.
Status AddPaths(const PlanNavigation& navigation, const Robot& robot, const PlanRequest& request,
                const StopCheck& stop, PlanResult* result);

}  // namespace vantage::internal
