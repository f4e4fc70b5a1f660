#include "vantage/voxel_query.h"

namespace vantage {

Status ValidateVoxelQuery(const VoxelQuery& query) {
  if (query.box) VANTAGE_RETURN_IF_ERROR(ValidateBox(*query.box, "box"));
  return Status::Ok();
}

VoxelCursor::VoxelCursor(std::shared_ptr<const WorkspaceGrid> grid, const VoxelQuery& query)
    : grid_(std::move(grid)), box_(query.box) {
  if (query.classes.empty()) wanted_[int(VoxelFilter::kOccupied)] = true;
  for (const VoxelFilter filter : query.classes) wanted_[int(filter)] = true;
}

bool VoxelCursor::Matches(std::uint32_t index) const {
  const WorkspaceGrid& grid = *grid_;
  switch (grid.Class(index)) {
    case VoxelClass::kFree:
      if (wanted_[int(VoxelFilter::kFree)]) return true;
      break;
    case VoxelClass::kOccupied:
      if (wanted_[int(VoxelFilter::kOccupied)]) return true;
      break;
    case VoxelClass::kUnknown:
      if (wanted_[int(VoxelFilter::kUnknown)]) return true;
      if (wanted_[int(VoxelFilter::kVisibleUnknown)] && grid.IsVisibleUnknown(index)) return true;
      if (wanted_[int(VoxelFilter::kFrontierUnknown)] && grid.IsFrontierUnknown(index)) return true;
      break;
  }
  return false;
}

bool VoxelCursor::Next(std::size_t max, std::vector<VoxelRecord>* out) {
  const WorkspaceGrid& grid = *grid_;
  std::size_t added = 0;
  for (; z_ < grid.dim(2) - 1; ++z_, y_ = 1) {
    for (; y_ < grid.dim(1) - 1; ++y_, x_ = 1) {
      for (; x_ < grid.dim(0) - 1; ++x_) {
        if (added == max) return true;
        const auto index =
            static_cast<std::uint32_t>(x_ + y_ * grid.Stride(1) + z_ * grid.Stride(2));
        if (!Matches(index)) continue;
        const Vec3 centre = grid.CenterAt(index);
        if (box_ && !box_->Contains(centre)) continue;
        out->push_back({centre, float(grid.Probability(index)), grid.Class(index)});
        ++added;
      }
    }
  }
  return added > 0;
}

}  // namespace vantage
