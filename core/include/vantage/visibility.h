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

// 8 bytes: a view's trace holds up to a million of them. Probability and entropy come from the
// grid (WorkspaceGrid::Probability / Entropy of `index`).
struct TracedVoxel {
  std::uint32_t index;  // cell of the WorkspaceGrid the trace was made on
  VoxelClass voxel_class;
  bool operator==(const TracedVoxel&) const = default;
};

struct TracedRay {
  std::uint32_t begin = 0;  // voxels [begin, end) of ViewTrace::voxels
  std::uint32_t end = 0;
  bool hit_occupied = false;  // the last voxel is occupied and stopped the ray
};

// Every ray of one view. Reused between views to avoid allocation.
struct ViewTrace {
  std::vector<TracedVoxel> voxels;  // ray by ray, in the sensor's ray order
  std::vector<TracedRay> rays;

  // The fast engine's staging: one buffer per SIMD lane plus one for the rays that do not walk,
  // each ray's buffer, and the walk's log of finished rays. Kept here so that reusing a trace
  // reuses them too; nothing to read.
  std::vector<TracedVoxel> lane_staging[9];
  std::vector<std::uint8_t> ray_lane;
  std::vector<std::uint64_t> finished_rays;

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

// The fast engine: the same traversal (OctoMap's DDA, step for step, in the same arithmetic) over
// the grid's flat arrays instead of a tree search per voxel, with no allocation per ray. With
// AVX-512 it walks eight rays at a time, one per vector lane (core/src/ray_walk.h).
class FastEngine final : public VisibilityEngine {
 public:
  // `allow_simd` false keeps to the scalar loop (which the tests compare as well).
  FastEngine(const WorkspaceGrid& grid, const Sensor& sensor, bool allow_simd = true);
  void Trace(const Pose& sensor_pose, ViewTrace* trace) const override;
  // Whether Trace walks eight rays at a time (AVX-512 on this CPU, and allowed).
  bool uses_simd() const;

 private:
  friend class WideViewTracer;
  void TraceScalar(const Pose& sensor_pose, ViewTrace* trace) const;
  void TraceWide(const Pose& sensor_pose, ViewTrace* trace) const;

  const WorkspaceGrid& grid_;
  const Sensor& sensor_;
  Box workspace_bounds_;
  VoxelKey workspace_min_;
  VoxelKey workspace_max_;
  std::int64_t index_offset_;  // grid index of key (x, y, z): x + y s1 + z s2 + index_offset_
  double resolution_;
  double resolution_factor_;
  bool wide_;
  std::uint32_t max_ray_voxels_ = 0;        // no ray records more (wide walk)
  std::vector<std::uint8_t> wide_classes_;  // workspace classes; the ring marked, to be trimmed
};

// The segment a ray of direction `direction` from `origin` traverses: inside `bounds` and
// within [min_depth, max_depth], its ends pulled in by a hair so float rounding keeps them
// inside. False when there is none. Both engines use it.
bool RaySegment(const Vec3& origin, const Vec3& direction, const Box& bounds, double min_depth,
                double max_depth, double resolution, Vec3* from, Vec3* to);

// The engine of `kind` over `grid`.
StatusOr<std::unique_ptr<VisibilityEngine>> MakeEngine(EngineKind kind, const WorkspaceGrid& grid,
                                                       const Sensor& sensor);

}  // namespace vantage
