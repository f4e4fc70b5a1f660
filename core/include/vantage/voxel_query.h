// The workspace voxels a viewer asks for: by class and inside a box, from a snapshot, a batch at a
// time (a stream never holds the whole answer).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "vantage/workspace_grid.h"

namespace vantage {

enum class VoxelFilter {
  kFree,
  kUnknown,
  kOccupied,
  kVisibleUnknown,   // unknown with a free face-neighbour
  kFrontierUnknown,  // visible unknown with an occupied face-neighbour
};

struct VoxelQuery {
  // A voxel matches when it passes any of these; none: occupied.
  std::vector<VoxelFilter> classes;
  // Only voxels whose centres lie in this box; none: the whole workspace.
  std::optional<Box> box;
};

// OK, or invalid_argument naming the field ("box ...").
Status ValidateVoxelQuery(const VoxelQuery& query);

struct VoxelRecord {
  Vec3 centre;
  float probability = 0.5f;
  VoxelClass voxel_class = VoxelClass::kUnknown;
};

// The voxels of a snapshot that a query matches, in x-fastest order. The cursor reads the snapshot
// only (never the model it was taken of), so the model may change meanwhile.
class VoxelCursor {
 public:
  // The query must be valid.
  VoxelCursor(std::shared_ptr<const WorkspaceGrid> grid, const VoxelQuery& query);

  // Appends up to `max` more matching voxels to `out`; false once none are left (then nothing was
  // appended).
  bool Next(std::size_t max, std::vector<VoxelRecord>* out);

 private:
  bool Matches(std::uint32_t index) const;

  std::shared_ptr<const WorkspaceGrid> grid_;
  bool wanted_[5] = {false, false, false, false, false};  // by VoxelFilter
  std::optional<Box> box_;
  int x_ = 1, y_ = 1, z_ = 1;  // the next cell to look at (the ring is at 0 and dim - 1)
};

}  // namespace vantage
