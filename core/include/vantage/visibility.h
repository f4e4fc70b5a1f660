// Visibility: the voxels each sensor ray traverses (Amanatides-Woo order) from a view, inside
// the workspace box and the sensor's depth range, up to and including the first occupied one.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vantage/sensor.h"
#include "vantage/workspace_grid.h"

namespace vantage {

struct TracedVoxel {
  std::uint32_t index;  // cell of the WorkspaceGrid the trace was made on
  double probability;   // occupancy probability (0.5 when never measured)
  VoxelClass voxel_class;
};

struct TracedRay {
  std::uint32_t begin = 0;  // voxels [begin, end) of ViewTrace::voxels
  std::uint32_t end = 0;
  bool hit_occupied = false;  // the last voxel is occupied and stopped the ray
};

// Every ray of one view. Reused between views to avoid allocation.
struct ViewTrace {
  std::vector<TracedVoxel> voxels;
  std::vector<TracedRay> rays;

  void Clear() {
    voxels.clear();
    rays.clear();
  }
};

enum class EngineKind { kReference, kFast };
const char* EngineKindName(EngineKind kind);
StatusOr<EngineKind> EngineKindFromName(const std::string& name);

class VisibilityEngine {
 public:
  virtual ~VisibilityEngine() = default;
  // Fills `trace` (cleared first) with the rays of `sensor` placed at `sensor_pose`.
  // Safe to call from several threads at once with distinct traces.
  virtual void Trace(const Pose& sensor_pose, ViewTrace* trace) const = 0;
};

// The oracle: OctoMap's own ray key computation and a tree search per voxel. Simple and plainly
// correct; the fast engine must agree with it exactly.
class ReferenceEngine final : public VisibilityEngine {
 public:
  ReferenceEngine(const WorkspaceGrid& grid, const Sensor& sensor);
  void Trace(const Pose& sensor_pose, ViewTrace* trace) const override;

 private:
  const WorkspaceGrid& grid_;
  const Sensor& sensor_;
  Box workspace_bounds_;  // the workspace voxels' outer faces
};

// The engine of `kind` over `grid`. (The fast engine is not built yet: it is rejected.)
StatusOr<std::unique_ptr<VisibilityEngine>> MakeEngine(EngineKind kind, const WorkspaceGrid& grid,
                                                       const Sensor& sensor);

}  // namespace vantage
