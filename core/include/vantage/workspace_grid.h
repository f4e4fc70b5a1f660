// A flat, read-only snapshot of the workspace box, with a one-voxel ring around it so neighbour
// lookups need no bounds checks; evaluation and derived classes read it instead of descending the
// tree. A map holds few distinct log-odds values (sums of the hit and miss updates, clamped), so
// each voxel stores a class byte and an index into a palette of the distinct values with their
// probability and entropy computed once, and the fast engine's class byte (the ring marked):
// 6 bytes a voxel.
//
// The cells (WorkspaceCells) can be kept by their model and updated by its scans, voxel by voxel:
// then a plan takes them as they are instead of a pass over the tree. They are shared while a
// snapshot (WorkspaceGrid) holds them and copied before a scan writes to them, so a snapshot
// never changes under its reader.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <vector>

#include "vantage/partial_model.h"

namespace vantage {

// The fast engine's class of a ring cell (and of the 8 bytes of tail it may read past the end):
// walked over, recorded, then trimmed from the trace.
inline constexpr std::uint8_t kRingWalkClass = 0xFF;

class WorkspaceCells {
 public:
  // Every voxel of the box and its ring, read from the tree (one pass over its leaves).
  explicit WorkspaceCells(const PartialModel& model);

  // The bytes the cells of a workspace key box take.
  static std::uint64_t BytesFor(const KeyBox& workspace);
  std::uint64_t bytes() const;

  // The voxel at `key` now holds `log_odds`; a key outside the box and its ring is ignored.
  void Set(const VoxelKey& key, float log_odds);
  // Every voxel of `box` (keys, inclusive) now holds `log_odds`; what lies outside the box and its
  // ring is ignored.
  void SetBox(const KeyBox& box, float log_odds);
  // The log-odds the voxel at `key` holds (0: unmeasured); none for a key outside the box and its
  // ring.
  std::optional<float> LogOdds(const VoxelKey& key) const;

  // The workspace voxels by class, and the visible and frontier unknown ones (ModelStats' five
  // counts). Kept per block of 16^3 voxels: only the blocks a class change touched since the last
  // call are counted again, so a scan's stats follow the voxels it changed. Safe to call from
  // several threads at once.
  struct ClassCounts {
    std::uint64_t occupied = 0, free = 0, unknown = 0, visible_unknown = 0, frontier_unknown = 0;
  };
  ClassCounts Counts() const;

 private:
  friend class WorkspaceGrid;
  std::uint32_t PaletteEntry(float log_odds);
  // Marks the blocks whose counts a class change at padded cell `cell` can change: its own and
  // those of its face-neighbours (their visible and frontier flags).
  void MarkChanged(const int cell[3]);
  // Marks the blocks an extent of measured voxels (keys) makes worth counting.
  void MarkStale(const KeyBox& extent);
  std::size_t BlockOf(int bx, int by, int bz) const;
  int BlockSpan(int block, int axis) const;  // the workspace voxels of a block on an axis
  void CountBlock(std::size_t block, ClassCounts* counts) const;

  static constexpr int kBlockEdge = 16;
  // A mutex that a copy of the cells does not share.
  struct CountsMutex {
    CountsMutex() = default;
    CountsMutex(const CountsMutex&) {}
    CountsMutex& operator=(const CountsMutex&) { return *this; }
    std::mutex mutex;
  };

  OccupancyBand band_;
  VoxelKey origin_key_;
  int dims_[3];
  std::int64_t strides_[3];
  std::vector<std::uint32_t> palette_index_;
  std::vector<VoxelClass> class_;
  std::vector<std::uint8_t> walk_class_;  // class_, with the ring (and a tail) kRingWalkClass
  std::vector<float> palette_log_odds_;
  std::vector<double> palette_probability_;
  std::vector<double> palette_entropy_;
  std::vector<VoxelClass> palette_class_;
  std::unordered_map<float, std::uint32_t> palette_of_;
  // The entry Set found last: a scan's updates are mostly the same few values (none yet: NaN
  // equals nothing).
  float last_log_odds_ = std::numeric_limits<float>::quiet_NaN();
  std::uint32_t last_entry_ = 0;
  // The blocks of the workspace (its voxels, x-fastest from the box's low corner), their counts
  // and whether a change since they were counted makes them stale.
  int blocks_[3];
  mutable CountsMutex counts_mutex_;
  mutable std::vector<ClassCounts> block_counts_;
  mutable std::vector<std::uint8_t> block_stale_;
};

class WorkspaceGrid {
 public:
  // The model's kept cells if it keeps them (PartialModel::KeepSnapshot), else fresh ones.
  explicit WorkspaceGrid(const PartialModel& model);

  // Cells of the padded grid (box plus the ring).
  std::uint32_t size() const { return size_; }
  int dim(int axis) const { return dims_[axis]; }
  // The padded grid covers keys [origin_key, origin_key + dim - 1] on each axis.
  std::uint32_t Index(const VoxelKey& key) const;  // key must be contained
  VoxelKey KeyAt(std::uint32_t index) const;
  // The cell's centre (from the grid alone: the model is not read).
  Vec3 CenterAt(std::uint32_t index) const;
  bool InWorkspace(std::uint32_t index) const;

  float LogOdds(std::uint32_t index) const { return palette_log_odds_[palette_index_[index]]; }
  double Probability(std::uint32_t index) const {
    return palette_probability_[palette_index_[index]];
  }
  // H(p) of the voxel, as Entropy(Probability(index)).
  double Entropy(std::uint32_t index) const { return palette_entropy_[palette_index_[index]]; }
  VoxelClass Class(std::uint32_t index) const { return class_[index]; }
  // The class array, for the scalar walk's inner loop.
  const VoxelClass& ClassData() const { return *class_; }
  // The class bytes with the ring kRingWalkClass and 8 bytes of tail, for the AVX-512 walk.
  const std::uint8_t* WalkClassData() const { return cells_->walk_class_.data(); }

  bool IsVisibleUnknown(std::uint32_t index) const;
  bool IsFrontierUnknown(std::uint32_t index) const;
  std::optional<Vec3> Normal(std::uint32_t index) const;
  // Index offset of the face-neighbour in direction axis (0..2), sign (+1/-1).
  std::int64_t Stride(int axis) const { return strides_[axis]; }

  // fn(index) for the indices of the workspace voxels (ring excluded), in x-fastest order.
  template <typename Fn>
  void ForEachWorkspaceIndex(Fn&& fn) const {
    for (int z = 1; z < dims_[2] - 1; ++z) {
      for (int y = 1; y < dims_[1] - 1; ++y) {
        auto index = static_cast<std::uint32_t>(1 + y * strides_[1] + z * strides_[2]);
        for (int x = 1; x < dims_[0] - 1; ++x, ++index) fn(index);
      }
    }
  }

  // The model the snapshot was taken of; it must outlive the calls of this.
  const PartialModel& model() const { return *model_; }

 private:
  const PartialModel* model_;
  double resolution_;
  std::shared_ptr<const WorkspaceCells> cells_;
  VoxelKey origin_key_;
  int dims_[3];
  std::int64_t strides_[3];
  // The cells' arrays, read on every traced voxel without going through cells_.
  std::uint32_t size_;
  const std::uint32_t* palette_index_;
  const VoxelClass* class_;
  const float* palette_log_odds_;
  const double* palette_probability_;
  const double* palette_entropy_;
};

}  // namespace vantage
