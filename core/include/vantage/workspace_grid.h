// A flat, read-only snapshot of the workspace box: one log-odds value and one class per voxel,
// with a one-voxel ring around the box so neighbour lookups need no bounds checks. Taken once
// per plan request; evaluation and derived classes read it instead of descending the tree.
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
  bool ContainsKey(const VoxelKey& key) const;
  std::uint32_t Index(const VoxelKey& key) const;  // key must be contained
  VoxelKey KeyAt(std::uint32_t index) const;
  bool InWorkspace(std::uint32_t index) const;

  float LogOdds(std::uint32_t index) const { return log_odds_[index]; }
  double Probability(std::uint32_t index) const;
  VoxelClass Class(std::uint32_t index) const { return class_[index]; }

  bool IsVisibleUnknown(std::uint32_t index) const;
  bool IsFrontierUnknown(std::uint32_t index) const;
  std::optional<Vec3> Normal(std::uint32_t index) const;
  // Index offset of the face-neighbour in direction axis (0..2), sign (+1/-1).
  std::int64_t Stride(int axis) const { return strides_[axis]; }

  // Indices of the workspace voxels (ring excluded), in x-fastest order.
  std::vector<std::uint32_t> WorkspaceIndices() const;

  const PartialModel& model() const { return *model_; }

 private:
  const PartialModel* model_;
  VoxelKey origin_key_;
  int dims_[3];
  std::int64_t strides_[3];
  std::vector<float> log_odds_;
  std::vector<VoxelClass> class_;
};

}  // namespace vantage
