// A flat, read-only snapshot of the workspace box, with a one-voxel ring around it so neighbour
// lookups need no bounds checks. Taken once per plan request; evaluation and derived classes read
// it instead of descending the tree. A map holds few distinct log-odds values (sums of the hit
// and miss updates, clamped), so each voxel stores a class byte and an index into a palette of
// the distinct values with their probability and entropy computed once: 5 bytes a voxel.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "vantage/partial_model.h"

namespace vantage {

class WorkspaceGrid {
 public:
  explicit WorkspaceGrid(const PartialModel& model);

  // Cells of the padded grid (box plus the ring).
  std::uint32_t size() const { return static_cast<std::uint32_t>(class_.size()); }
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
  // The class array, for the fast engine's inner loop.
  const VoxelClass& ClassData() const { return class_.front(); }

  bool IsVisibleUnknown(std::uint32_t index) const;
  bool IsFrontierUnknown(std::uint32_t index) const;
  std::optional<Vec3> Normal(std::uint32_t index) const;
  // Index offset of the face-neighbour in direction axis (0..2), sign (+1/-1).
  std::int64_t Stride(int axis) const { return strides_[axis]; }

  // Indices of the workspace voxels (ring excluded), in x-fastest order.
  std::vector<std::uint32_t> WorkspaceIndices() const;

  // The model the snapshot was taken of; it must outlive the calls of this.
  const PartialModel& model() const { return *model_; }

 private:
  const PartialModel* model_;
  double resolution_;
  VoxelKey origin_key_;
  int dims_[3];
  std::int64_t strides_[3];
  std::vector<std::uint32_t> palette_index_;
  std::vector<VoxelClass> class_;
  std::vector<float> palette_log_odds_;
  std::vector<double> palette_probability_;
  std::vector<double> palette_entropy_;
};

}  // namespace vantage
