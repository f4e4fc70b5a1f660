// Synthesis methods propose candidate sensor poses from the partial model.
#pragma once

#include <vector>

#include "vantage/partial_model.h"
#include "vantage/robot.h"
#include "vantage/sensor.h"
#include "vantage/view.h"
#include "vantage/workspace_grid.h"

namespace vantage {

struct SynthesisContext {
  const PartialModel& model;
  const WorkspaceGrid& grid;
  const Sensor& sensor;
  const Robot& robot;
  Vec3 object_center;  // the workspace box centre
};

// The radius of a view sphere fitted to the workspace and the camera (view_sphere's radius 0):
// the distance from the workspace centre at which the workspace's longest edge, a fifth more for
// margin, spans the sensor's narrower field of view, but no farther than where neighbouring rays
// fall 3/4 of a voxel apart; kept between the sensor's depths (beyond the workspace's half-edge).
double FittedViewSphereRadius(const SynthesisContext& context);

class SynthesisMethod {
 public:
  virtual ~SynthesisMethod() = default;
  // Candidate sensor poses, in a deterministic order.
  virtual StatusOr<std::vector<Pose>> Generate(const SynthesisContext& context,
                                               const StopCheck& stop) const = 0;
  // The same candidates as views. A view whose state is empty is solved by the robot (inverse
  // kinematics); a method that samples robot states gives them, so none is solved again.
  virtual StatusOr<std::vector<View>> GenerateViews(const SynthesisContext& context,
                                                    const StopCheck& stop) const;
  // What Generate allocates in proportion to the workspace (a byte a voxel, say), reserved in the
  // plan's memory budget before it runs; 0 when it allocates nothing of the kind.
  virtual std::uint64_t WorkspaceBytes(const WorkspaceGrid& grid) const {
    (void)grid;
    return 0;
  }
};

inline StatusOr<std::vector<View>> SynthesisMethod::GenerateViews(const SynthesisContext& context,
                                                                  const StopCheck& stop) const {
  StatusOr<std::vector<Pose>> poses = Generate(context, stop);
  if (!poses.ok()) return poses.status();
  std::vector<View> views;
  views.reserve(poses->size());
  for (const Pose& pose : *poses) views.push_back(View{pose, {}});
  return views;
}

}  // namespace vantage
