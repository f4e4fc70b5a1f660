// The seam between the engines and the ray walks: what a walk needs of the grid, and the two
// things every walk does (trace a view for the fast engine; mark a scan's ray keys for dense
// integration). One implementation per walk: scalar_walk.cc and avx512_walk.cc.
#pragma once

#include <octomap/octomap_types.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "vantage/ray_walk.h"
#include "vantage/visibility.h"

namespace vantage::internal {

// A view walk's fixed inputs: the grid and the sensor, and the grid's geometry in keys and cells.
struct ViewWalkSetUp {
  ViewWalkSetUp(const WorkspaceGrid& grid, const Sensor& sensor);

  const WorkspaceGrid& grid;
  const Sensor& sensor;
  Box bounds;  // the workspace voxels' outer faces
  VoxelKey workspace_min;
  VoxelKey workspace_max;
  std::int64_t stride[3];     // grid index offsets of a step along each axis
  std::int64_t index_offset;  // grid index of key k: sum of k[i] * stride[i], plus this
  double resolution;
  double resolution_factor;  // 1 / resolution, as OctoMap computes it
};

// Traces views for one grid and sensor: the voxels of every ray, as the reference engine lists
// them. Safe to call from several threads at once with distinct traces.
class ViewWalker {
 public:
  virtual ~ViewWalker() = default;
  // The rays of `band` (valid for the sensor), as VisibilityEngine::TraceRows; `stop` may be null.
  virtual void Trace(const Pose& sensor_pose, RowBand band, ViewTrace* trace,
                     const StopCheck* stop) const = 0;
};

// A byte map over a box of keys, x fastest: cell of key k is sum of (k[i] - lo[i]) * stride[i].
// `shared`: several threads mark it at once (with atomics); otherwise it is the caller's own.
struct KeyMap {
  std::uint8_t* cells;
  bool shared;
  int lo[3];
  std::int64_t dims[3];
  std::int64_t stride[3];  // 1, dims[0], dims[0] * dims[1]
  std::size_t Cell(const int key[3]) const {
    return std::size_t((key[0] - lo[0]) * stride[0] + (key[1] - lo[1]) * stride[1] +
                       (key[2] - lo[2]) * stride[2]);
  }
};

// A ray of a scan, for key marking: from the scan's origin to `end`. Of the keys computeRayKeys
// lists for it, those whose voxel the ray enters at parameter >= record_from are recorded (the
// parameter is the distance along the ray, the origin's voxel entered at 0); the walk may stop once
// past stop_after. -inf and +inf record every key. With advance_to > 0 the walk starts as
// computeRayKeys' loop is once past every border below it (AdvanceTo, exact); it must lie below
// record_from, and two voxels before the segment's end.
struct MarkedRay {
  octomap::point3d end;
  double record_from;
  double stop_after;
  double advance_to;
};

// Sets `bit` in the map's cell. A shared map's threads only ever set bits, and it is read after
// they join, so relaxed atomics suffice.
inline void MarkCell(const KeyMap& map, std::size_t cell, std::uint8_t bit) {
  if (!map.shared) {
    map.cells[cell] |= bit;
    return;
  }
  std::atomic_ref<std::uint8_t> byte(map.cells[cell]);
  if ((byte.load(std::memory_order_relaxed) & bit) == 0) {
    byte.fetch_or(bit, std::memory_order_relaxed);
  }
}

class RayWalker {
 public:
  virtual ~RayWalker() = default;
  virtual RayWalk kind() const = 0;
  virtual std::unique_ptr<ViewWalker> ForView(const ViewWalkSetUp& set_up) const = 0;
  // Marks bit 1 of the cell of every recorded key (see MarkedRay) computeRayKeys lists for the
  // rays[i], i < count (the end voxel is not listed). Every recorded key must lie in the map's box.
  virtual void MarkRayKeys(const octomap::point3d& origin, const MarkedRay* rays, std::size_t count,
                           double resolution, const KeyMap& map) const = 0;
  // Frees the buffers its views keep between traces.
  virtual void ReleaseBuffers() const {}
};

// The walker of `walk`; the scalar one where this build or CPU cannot run it.
const RayWalker& WalkerFor(RayWalk walk);

const RayWalker& ScalarWalker();
// Null unless this build has the AVX-512 walk (x86-64); the CPU is not checked.
const RayWalker* Avx512Walker();

}  // namespace vantage::internal
