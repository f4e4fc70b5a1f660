// The partial model: a probabilistic occupancy octree (OctoMap) of the workspace, with the voxel
// classes of the VPL paper. OctoMap is wrapped, never exposed: callers work in keys and
// coordinates and never see node pointers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/geometry.h"
#include "vantage/ray_walk.h"
#include "vantage/status.h"

namespace octomap {
class OcTree;
}

namespace vantage {

// A voxel's address at the finest depth of the tree: one 16-bit coordinate per axis, laid out as
// OctoMap's keys are (the key of coordinate c is floor(c / resolution) + 32768), but a type of
// our own, so that no OctoMap header reaches a user of core.
struct VoxelKey {
  std::uint16_t coordinates[3] = {0, 0, 0};

  VoxelKey() = default;
  constexpr VoxelKey(std::uint16_t x, std::uint16_t y, std::uint16_t z) : coordinates{x, y, z} {}
  std::uint16_t& operator[](int axis) { return coordinates[axis]; }
  const std::uint16_t& operator[](int axis) const { return coordinates[axis]; }
  bool operator==(const VoxelKey&) const = default;
};

enum class VoxelClass : std::uint8_t { kFree = 0, kUnknown = 1, kOccupied = 2 };

// The probability interval of the unknown class; below it is free, above it occupied.
struct OccupancyBand {
  double unknown_min = 0.45;
  double unknown_max = 0.55;

  VoxelClass Classify(double probability) const {
    if (probability < unknown_min) return VoxelClass::kFree;
    if (probability > unknown_max) return VoxelClass::kOccupied;
    return VoxelClass::kUnknown;
  }
  bool IsUnknown(double probability) const {
    return probability >= unknown_min && probability <= unknown_max;
  }
};

// Where a scan updates the model.
enum class IntegrationRegion {
  // The workspace box and its one-voxel ring, all that planning reads: each ray is walked exactly
  // as OctoMap walks it, but updates only voxels there, and an end point outside updates nothing.
  // Inside, the map is leaf for leaf the one insertPointCloud makes; outside nothing is written.
  kWorkspace,
  // Every voxel the rays pass, as OctoMap's insertPointCloud: the whole OctoMap.
  kEverywhere,
};

// How a scan's rays update voxels that hold a surface.
enum class SurfaceUpdate {
  // A surface once seen stays: a hit makes a voxel occupied whatever misses it had (a ray that
  // grazed it before), and a miss does not lower a voxel that is occupied. Rays that pass a
  // surface voxel's corner on their way to the surface beyond would otherwise wear seen surface
  // back into the unknown band or free space, and a plan would see the object's inside behind it.
  kKeep,
  // OctoMap's own update (insertPointCloud): every hit and miss adds its log-odds. For scenes that
  // move, where free space must clear what was there.
  kOctomap,
};
const char* SurfaceUpdateName(SurfaceUpdate update);
StatusOr<SurfaceUpdate> SurfaceUpdateFromName(const std::string& name);

struct PartialModelConfig {
  double resolution = 0.01;  // metres, edge of the finest voxel
  // Where the object lies: the voxels whose centres are inside. Unmeasured ones count as unknown
  // (p = 0.5); metrics and visibility ignore everything outside.
  Box workspace{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3)};
  double prob_hit = 0.7;      // sensor model, probability update of an end point
  double prob_miss = 0.4;     // sensor model, probability update of a traversed voxel
  double clamp_min = 0.1192;  // occupancy clamping (OctoMap's defaults)
  double clamp_max = 0.971;
  OccupancyBand band;
  // Where scans update the model unless a scan says otherwise.
  IntegrationRegion integration_region = IntegrationRegion::kWorkspace;
  SurfaceUpdate surface_update = SurfaceUpdate::kKeep;
};

// OK or an invalid_argument naming the field ("model.resolution must be > 0, got 0").
Status ValidateModelConfig(const PartialModelConfig& config);

// Inclusive key range of the workspace box.
struct KeyBox {
  VoxelKey min;
  VoxelKey max;
  bool Contains(const VoxelKey& key) const {
    for (int axis = 0; axis < 3; ++axis) {
      if (key[axis] < min[axis] || key[axis] > max[axis]) return false;
    }
    return true;
  }
  std::uint64_t VoxelCount() const {
    std::uint64_t count = 1;
    for (int axis = 0; axis < 3; ++axis) count *= std::uint64_t(max[axis] - min[axis] + 1);
    return count;
  }
};

// What looks like a caller's mistake in a scan that was integrated all the same.
enum class ScanWarningCode {
  kNoWorkspaceVoxel,  // no point and no ray of the scan reached the workspace box
  // The session's checks of a scan against its sensor (scan_diagnostics.cc):
  kEveryPointBeyondRange,  // another unit (centimetres, millimetres)?
  kBodyFrame,              // the points lie along x, as in a body frame, not the optical frame
  kWorldFrameLooksLikeSensorFrame,  // FRAME_WORLD, but the points are the sensor's
  kQuaternionOrder,                 // the orientation looks like x, y, z, w
  kNoMisses,  // a first scan without misses from a sensor that has pixels without a return
};

// What the code says in a few words ("every point beyond range").
const char* ScanWarningName(ScanWarningCode code);

struct ScanWarning {
  ScanWarningCode code;
  std::string message;  // a sentence saying what was seen and what to check
};

struct IntegrationStats {
  std::size_t points = 0;               // end points given
  std::size_t points_beyond_range = 0;  // end points that only cleared free space
  std::size_t misses = 0;               // rays without a return given
  std::size_t points_in_workspace = 0;  // end points within range inside the workspace box
  std::size_t rays_in_workspace = 0;    // rays (points and misses) that cross the workspace box
  std::vector<ScanWarning> warnings;
  bool dense = false;    // took the dense path (see IntegrationOptions)
  bool clipped = false;  // updated the workspace box and its ring only
  bool covered = false;  // its misses found their voxels by the cover (IntegrationOptions)
};

class ThreadPool;
class WorkspaceCells;

enum class MissMarking { kAuto, kWalk, kCover };

struct IntegrationOptions {
  // The dense path: the rays' voxel keys are computed in parallel (OctoMap's computeRayKeys'
  // traversal, replicated by the ray walk) and de-duplicated in a flat byte map over the scan's
  // bounding box instead of OctoMap's hash sets, each voxel updated once, inner nodes once at the
  // end. The map is leaf for leaf the one insertPointCloud makes. false: plain insertPointCloud.
  bool dense = true;
  RayWalk walk = DefaultRayWalk();  // the dense path's walk (the tests compare both)
  // Where the scan updates the model; empty: the model's integration_region. The plain path
  // (dense false, or a fallback) is OctoMap's own and updates everywhere.
  std::optional<IntegrationRegion> region;
  ThreadPool* pool = nullptr;  // for the parallel part; none: this thread only
  // A scan whose byte map would hold more voxels falls back to the plain path; clipped to the
  // workspace, the map is the workspace's (and its ring's) whatever its size, and never falls back.
  std::uint64_t max_dense_voxels = 64ull << 20;
  // How a clipped scan's rays without a return find their voxels: each ray walked (kWalk), or each
  // voxel of the box finding the rays that pass it (kCover; miss_cover.h), where the geometry
  // allows (the sensor outside the box, the box in front of it). The same map either way; kAuto
  // takes the one with less work (the rays that cross the box times the voxels each crosses,
  // against the box's voxels).
  MissMarking miss_marking = MissMarking::kAuto;
};

struct ModelStats {
  // Voxels of the workspace box at the finest resolution, by class.
  std::uint64_t occupied = 0;
  std::uint64_t free = 0;
  std::uint64_t unknown = 0;
  std::uint64_t visible_unknown = 0;
  std::uint64_t frontier_unknown = 0;
  std::uint64_t workspace_voxels = 0;
  // The octree as a whole.
  std::size_t tree_nodes = 0;
  std::size_t tree_leaves = 0;
  std::size_t memory_bytes = 0;
  std::uint64_t scans = 0;
};

enum class ModelFormat {
  kBinary,  // .bt: maximum-likelihood free/occupied, compact
  kFull,    // .ot: full log-odds per voxel
};
// ".bt" / ".ot" (or "bt" / "ot") to a format; invalid_argument otherwise.
StatusOr<ModelFormat> ModelFormatFromName(const std::string& name);

class PartialModel {
 public:
  static StatusOr<PartialModel> Create(const PartialModelConfig& config);
  // Reads a .bt or .ot stream; the file's resolution replaces config.resolution. The loaded
  // model counts no scans of its own, but has measurements.
  static StatusOr<PartialModel> Load(std::istream& in, ModelFormat format,
                                     PartialModelConfig config);
  // The same from the file's bytes, read in place.
  static StatusOr<PartialModel> Load(std::string_view file, ModelFormat format,
                                     PartialModelConfig config);
  // The count of scans a restored model holds (a snapshot's). A snapshot keeps no record per
  // scan, so its scans count as having reached the workspace.
  void set_scans_integrated(std::uint64_t scans) {
    scans_ = scans;
    workspace_reached_ = workspace_reached_ || scans > 0;
  }

  PartialModel(const PartialModel& other);
  PartialModel& operator=(const PartialModel& other);
  PartialModel(PartialModel&&) noexcept;
  PartialModel& operator=(PartialModel&&) noexcept;
  ~PartialModel();

  const PartialModelConfig& config() const { return config_; }
  double resolution() const { return config_.resolution; }
  const KeyBox& workspace_keys() const { return workspace_keys_; }
  // The outer faces of the workspace voxels.
  Box WorkspaceBounds() const;
  std::uint64_t scans_integrated() const { return scans_; }
  // False while scans were integrated but none of their points or rays reached the workspace box
  // (true for a model that was loaded or restored).
  bool WorkspaceReached() const { return workspace_reached_ || scans_ == 0; }
  // "reached the workspace box (...) to (...) m: check ...", the end of the sentence that says
  // no point or ray of a scan reached the workspace.
  std::string NoWorkspaceVoxelSentence() const;
  // True once any voxel has been measured (by a scan, a load or SetProbability).
  bool HasMeasurements() const;

  // Integrates one scan: end points in the world frame seen from `sensor_origin`. Points beyond
  // max_range (<= 0: unlimited) clear free space up to max_range only; occupied wins over free
  // within one scan (OctoMap's semantics). Invalid input leaves the model unchanged.
  StatusOr<IntegrationStats> Integrate(const std::vector<Vec3>& points_world,
                                       const Vec3& sensor_origin, double max_range,
                                       const IntegrationOptions& options = {});
  // What Integrate checks before it changes anything: OK exactly when it would accept the scan.
  Status ValidateScan(const std::vector<Vec3>& points_world,
                      const std::vector<Vec3>& miss_directions, const Vec3& sensor_origin,
                      double max_range) const;
  // The same with rays without a return, by their unit directions (world frame): each clears free
  // space out to max_range (which must be > 0), ending at sensor_origin + direction * max_range in
  // OctoMap's float arithmetic, as insertPointCloud ends a point beyond max range whose direction
  // from the origin is `direction`.
  StatusOr<IntegrationStats> Integrate(const std::vector<Vec3>& points_world,
                                       const std::vector<Vec3>& miss_directions,
                                       const Vec3& sensor_origin, double max_range,
                                       const IntegrationOptions& options = {});

  // The octree's memory now (OctoMap's count of its nodes; a walk of the tree).
  std::size_t MemoryBytes() const;
  // At most how much a scan can make the octree grow, known before it is integrated: every voxel
  // its rays could pass (the ray's length over the resolution, sqrt(3)-fold for the diagonal, and
  // the end voxels) as a new leaf of kBytesPerNewVoxel, but in `region` kWorkspace never more than
  // a full workspace box and its ring less `current_bytes` (MemoryBytes() now, which the caller
  // keeps: it is a walk of the tree). For refusing work up front, not for accounting.
  static constexpr std::size_t kBytesPerNewVoxel = 128;
  std::uint64_t GrowthBoundBytes(const std::vector<Vec3>& points_world,
                                 const std::vector<Vec3>& miss_directions,
                                 const Vec3& sensor_origin, double max_range,
                                 std::optional<IntegrationRegion> region,
                                 std::size_t current_bytes) const;

  // Sets one voxel's occupancy directly: prior knowledge (a known table top), or a hand-built
  // scene. probability in (0, 1), clamped like a measurement.
  Status SetProbability(const VoxelKey& key, double probability);

  // Coordinates <-> keys. KeyOf is empty outside the tree's addressable range.
  std::optional<VoxelKey> KeyOf(const Vec3& point) const;
  Vec3 CenterOf(const VoxelKey& key) const;
  bool InWorkspace(const VoxelKey& key) const { return workspace_keys_.Contains(key); }

  bool IsMeasured(const VoxelKey& key) const;
  // Occupancy probability; 0.5 for a voxel never measured.
  double Probability(const VoxelKey& key) const;
  float LogOdds(const VoxelKey& key) const;
  VoxelClass Classify(const VoxelKey& key) const;
  // Unknown with at least one free face-neighbour.
  bool IsVisibleUnknown(const VoxelKey& key) const;
  // Visible unknown with at least one occupied face-neighbour.
  bool IsFrontierUnknown(const VoxelKey& key) const;
  // Unit normal of an occupied or visible-unknown voxel, pointing toward its free
  // face-neighbours; empty for other voxels or when the free neighbours cancel out.
  std::optional<Vec3> Normal(const VoxelKey& key) const;

  // Keys of voxels in the workspace box, in x-fastest order.
  std::vector<VoxelKey> VoxelsOfClass(VoxelClass voxel_class) const;
  std::vector<VoxelKey> VisibleUnknownVoxels() const;
  std::vector<VoxelKey> FrontierUnknownVoxels() const;

  // The keys a segment passes through, in order from `from` to `to`, both end voxels included
  // (OctoMap's ray key computation). False if the segment leaves the addressable range.
  bool RayKeys(const Vec3& from, const Vec3& to, std::vector<VoxelKey>* keys) const;

  // fn(extent, log_odds) for every measured leaf overlapping `box`, its key extent clipped to
  // the box (a pruned leaf covers several voxels). No order is promised.
  void ForEachLeaf(const KeyBox& box, const std::function<void(const KeyBox&, float)>& fn) const;

  ModelStats Stats() const;

  Status Save(std::ostream& out, ModelFormat format) const;

  // The workspace's flat snapshot (workspace_grid.h). A model that keeps it builds it once and then
  // updates it with every scan and SetProbability, voxel by voxel, so that a plan finds it ready
  // rather than making a pass over the tree. A snapshot taken meanwhile does not change: cells a
  // snapshot shares are copied before a scan writes to them.
  void KeepSnapshot();
  bool KeepsSnapshot() const { return snapshot_ != nullptr; }
  // The kept cells, or fresh ones (a pass over the tree) when none are kept.
  std::shared_ptr<const WorkspaceCells> SnapshotCells() const;
  // The kept cells' bytes (0 when none are kept), and what the cells of a configuration take.
  std::uint64_t KeptSnapshotBytes() const;
  // What the next scan allocates to copy the kept cells before it writes to them: their bytes
  // while a snapshot (a plan's, a voxel stream's) shares them, else 0.
  std::uint64_t SnapshotCopyBytes() const;
  static std::uint64_t SnapshotBytesFor(const PartialModelConfig& config);

 private:
  PartialModel(PartialModelConfig config, std::unique_ptr<octomap::OcTree> tree);
  void ApplyConfigToTree();
  // The kept cells, ready for a scan to write (copied first if a snapshot shares them); null when
  // none are kept.
  WorkspaceCells* WritableSnapshot();

  PartialModelConfig config_;
  std::unique_ptr<octomap::OcTree> tree_;
  KeyBox workspace_keys_;
  std::uint64_t scans_ = 0;
  bool workspace_reached_ = false;
  std::shared_ptr<WorkspaceCells> snapshot_;
};

}  // namespace vantage
