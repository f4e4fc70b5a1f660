// Visibility: the voxels each sensor ray traverses (Amanatides-Woo order) from a view, inside
// the workspace box and the sensor's depth range, up to and including the first occupied one.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vantage/ray_walk.h"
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
  bool stopped = false;  // the stop check said stop, or the allowance ran out: partial, dropped
  // The voxels the trace and its walk's own buffers may hold (0: no limit), set by the caller and
  // kept across Clear: a walk that would pass it stops, over_allowance and stopped set.
  std::size_t max_voxels = 0;
  bool over_allowance = false;

  void Clear() {
    voxels.clear();
    rays.clear();
    stopped = false;
    over_allowance = false;
  }
  // Whether the walk must stop with `held` voxels in its buffers; sets the flags if so.
  bool PassesAllowance(std::size_t held) {
    if (max_voxels == 0 || held <= max_voxels) return false;
    stopped = over_allowance = true;
    return true;
  }
};

enum class EngineKind { kReference, kFast };
const char* EngineKindName(EngineKind kind);
StatusOr<EngineKind> EngineKindFromName(const std::string& name);

// A band of a sensor's image rows: its rays [first_row * width, (first_row + rows) * width).
struct RowBand {
  int first_row = 0;
  int rows = 0;
};

// The rays a chunk of a view's trace holds by default: about this many, so that a chunk's voxels
// stay in cache while its consumer reads them and a thread's trace memory does not grow with the
// sensor.
inline constexpr int kChunkRays = 2048;
// The rows of `sensor` a chunk of about `chunk_rays` rays holds: chunk_rays / width, at least 1,
// at most the sensor's height (chunk_rays <= 0: the whole view).
int ChunkRows(const Sensor& sensor, int chunk_rays = kChunkRays);

class VisibilityEngine {
 public:
  virtual ~VisibilityEngine() = default;
  // Fills `trace` (cleared first) with the rays of `band` of `sensor` placed at `sensor_pose`,
  // ray i of the band being trace->rays[i]. Safe to call from several threads at once with
  // distinct traces. `stop` (may be null) is polled every few thousand rays, so that a large
  // sensor's view stops within milliseconds: a stop leaves the trace partial, `stopped` set.
  virtual void TraceRows(const Pose& sensor_pose, RowBand band, ViewTrace* trace,
                         const StopCheck* stop) const = 0;
  // Every ray of the view at once.
  void Trace(const Pose& sensor_pose, ViewTrace* trace, const StopCheck* stop) const;
  void Trace(const Pose& sensor_pose, ViewTrace* trace) const {
    Trace(sensor_pose, trace, nullptr);
  }
  // The view's rays a band of `rows_per_chunk` rows at a time, in sensor order: `chunk` holds each
  // band in turn (as TraceRows leaves it) when `consume(*chunk)` is called, which may change it.
  // False when the trace stopped (chunk->stopped; the stop check or the allowance): the view is
  // partial and what was consumed must be dropped. The stop is polled between chunks too.
  bool TraceInChunks(const Pose& sensor_pose, int rows_per_chunk, ViewTrace* chunk,
                     const StopCheck* stop, const std::function<void(ViewTrace&)>& consume) const;
  // With the engine's own chunk (set_chunk_rays; kChunkRays unless set).
  bool TraceInChunks(const Pose& sensor_pose, ViewTrace* chunk, const StopCheck* stop,
                     const std::function<void(ViewTrace&)>& consume) const {
    return TraceInChunks(sensor_pose, chunk_rows_, chunk, stop, consume);
  }
  void set_chunk_rays(int chunk_rays) { chunk_rows_ = ChunkRows(sensor_, chunk_rays); }
  int chunk_rows() const { return chunk_rows_; }
  const Sensor& sensor() const { return sensor_; }

 protected:
  explicit VisibilityEngine(const Sensor& sensor)
      : sensor_(sensor), chunk_rows_(ChunkRows(sensor)) {}

 private:
  const Sensor& sensor_;
  int chunk_rows_;
};

// The oracle: OctoMap's own ray key computation and a tree search per voxel. Simple and plainly
// correct; the fast engine must agree with it exactly.
class ReferenceEngine final : public VisibilityEngine {
 public:
  ReferenceEngine(const WorkspaceGrid& grid, const Sensor& sensor);
  void TraceRows(const Pose& sensor_pose, RowBand band, ViewTrace* trace,
                 const StopCheck* stop) const override;

 private:
  const WorkspaceGrid& grid_;
  Box workspace_bounds_;  // the workspace voxels' outer faces
};

namespace internal {
class ViewWalker;
}

// The fast engine: the same traversal (OctoMap's DDA, step for step, in the same arithmetic) over
// the grid's flat arrays instead of a tree search per voxel, with no allocation per ray. The walk
// (see ray_walk.h) is the scalar loop or eight rays at a time with AVX-512.
class FastEngine final : public VisibilityEngine {
 public:
  // A walk this build or CPU cannot run falls back to the scalar one.
  FastEngine(const WorkspaceGrid& grid, const Sensor& sensor, RayWalk walk = DefaultRayWalk());
  ~FastEngine() override;
  void TraceRows(const Pose& sensor_pose, RowBand band, ViewTrace* trace,
                 const StopCheck* stop) const override;
  // The walk that runs.
  RayWalk walk() const { return walk_; }

 private:
  RayWalk walk_;
  std::unique_ptr<internal::ViewWalker> walker_;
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
