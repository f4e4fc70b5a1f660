// Synthesis methods propose candidate sensor poses from the partial model.
#pragma once

#include <vector>

#include "vantage/partial_model.h"
#include "vantage/robot.h"
#include "vantage/sensor.h"
#include "vantage/workspace_grid.h"

namespace vantage {

struct SynthesisContext {
  const PartialModel& model;
  const WorkspaceGrid& grid;
  const Sensor& sensor;
  const Robot& robot;
  Vec3 object_center;  // the workspace box centre
};

class SynthesisMethod {
 public:
  virtual ~SynthesisMethod() = default;
  // Candidate sensor poses, in a deterministic order.
  virtual StatusOr<std::vector<Pose>> Generate(const SynthesisContext& context,
                                               const StopCheck& stop) const = 0;
};

}  // namespace vantage
