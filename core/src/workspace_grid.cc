#include "vantage/workspace_grid.h"

#include <octomap/octomap_utils.h>

#include "neighbourhood.h"
#include "vantage/metric.h"

namespace vantage {

WorkspaceCells::WorkspaceCells(const PartialModel& model) : band_(model.config().band) {
  const KeyBox& box = model.workspace_keys();
  // One ring of padding on each side; the workspace is validated to stay clear of the key edges.
  KeyBox padded = box;
  for (int axis = 0; axis < 3; ++axis) {
    padded.min[axis] = static_cast<std::uint16_t>(box.min[axis] - 1);
    padded.max[axis] = static_cast<std::uint16_t>(box.max[axis] + 1);
    origin_key_[axis] = padded.min[axis];
    dims_[axis] = padded.max[axis] - padded.min[axis] + 1;
  }
  strides_[0] = 1;
  strides_[1] = dims_[0];
  strides_[2] = std::int64_t(dims_[0]) * dims_[1];
  const std::size_t cells = std::size_t(strides_[2]) * dims_[2];
  // Palette entry 0 is the unmeasured voxel: log-odds 0, p = 0.5.
  PaletteEntry(0.0f);
  palette_index_.assign(cells, 0);
  class_.assign(cells, palette_class_[0]);
  model.ForEachLeaf(padded, [&](const KeyBox& extent, float log_odds) {
    const std::uint32_t palette = PaletteEntry(log_odds);
    const VoxelClass voxel_class = palette_class_[palette];
    for (int z = extent.min[2]; z <= extent.max[2]; ++z) {
      for (int y = extent.min[1]; y <= extent.max[1]; ++y) {
        std::size_t index =
            std::size_t((extent.min[0] - origin_key_[0]) + (y - origin_key_[1]) * strides_[1] +
                        (z - origin_key_[2]) * strides_[2]);
        for (int x = extent.min[0]; x <= extent.max[0]; ++x, ++index) {
          palette_index_[index] = palette;
          class_[index] = voxel_class;
        }
      }
    }
  });
  walk_class_.assign(cells + 8, kRingWalkClass);
  for (int z = 1; z < dims_[2] - 1; ++z) {
    for (int y = 1; y < dims_[1] - 1; ++y) {
      std::size_t index = std::size_t(1 + y * strides_[1] + z * strides_[2]);
      for (int x = 1; x < dims_[0] - 1; ++x, ++index) {
        walk_class_[index] = std::uint8_t(class_[index]);
      }
    }
  }
}

std::uint64_t WorkspaceCells::BytesFor(const KeyBox& workspace) {
  std::uint64_t cells = 1;
  for (int axis = 0; axis < 3; ++axis) {
    cells *= std::uint64_t(workspace.max[axis] - workspace.min[axis]) + 3;
  }
  return cells * (sizeof(std::uint32_t) + sizeof(VoxelClass) + sizeof(std::uint8_t)) + 8;
}

std::uint64_t WorkspaceCells::bytes() const {
  return palette_index_.capacity() * sizeof(std::uint32_t) + class_.capacity() +
         walk_class_.capacity() +
         palette_log_odds_.capacity() * (sizeof(float) + 2 * sizeof(double) + sizeof(VoxelClass));
}

std::uint32_t WorkspaceCells::PaletteEntry(float log_odds) {
  if (log_odds == last_log_odds_ && !palette_log_odds_.empty()) return last_entry_;
  const auto [it, added] = palette_of_.emplace(log_odds, std::uint32_t(palette_log_odds_.size()));
  if (added) {
    const double probability = octomap::probability(log_odds);
    palette_log_odds_.push_back(log_odds);
    palette_probability_.push_back(probability);
    palette_entropy_.push_back(vantage::Entropy(probability));
    palette_class_.push_back(band_.Classify(probability));
  }
  last_log_odds_ = log_odds;
  last_entry_ = it->second;
  return it->second;
}

void WorkspaceCells::Set(const VoxelKey& key, float log_odds) {
  std::int64_t index = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const int offset = int(key[axis]) - int(origin_key_[axis]);
    if (offset < 0 || offset >= dims_[axis]) return;
    index += offset * strides_[axis];
  }
  const std::uint32_t entry = PaletteEntry(log_odds);
  palette_index_[std::size_t(index)] = entry;
  const VoxelClass voxel_class = palette_class_[entry];
  class_[std::size_t(index)] = voxel_class;
  std::uint8_t& walk_class = walk_class_[std::size_t(index)];
  if (walk_class != kRingWalkClass) walk_class = std::uint8_t(voxel_class);
}

WorkspaceGrid::WorkspaceGrid(const PartialModel& model)
    : model_(&model), resolution_(model.resolution()), cells_(model.SnapshotCells()) {
  origin_key_ = cells_->origin_key_;
  for (int axis = 0; axis < 3; ++axis) {
    dims_[axis] = cells_->dims_[axis];
    strides_[axis] = cells_->strides_[axis];
  }
  size_ = static_cast<std::uint32_t>(cells_->class_.size());
  palette_index_ = cells_->palette_index_.data();
  class_ = cells_->class_.data();
  palette_log_odds_ = cells_->palette_log_odds_.data();
  palette_probability_ = cells_->palette_probability_.data();
  palette_entropy_ = cells_->palette_entropy_.data();
}

std::uint32_t WorkspaceGrid::Index(const VoxelKey& key) const {
  return static_cast<std::uint32_t>((key[0] - origin_key_[0]) * strides_[0] +
                                    (key[1] - origin_key_[1]) * strides_[1] +
                                    (key[2] - origin_key_[2]) * strides_[2]);
}

VoxelKey WorkspaceGrid::KeyAt(std::uint32_t index) const {
  const std::int64_t x = index % dims_[0];
  const std::int64_t y = (index / strides_[1]) % dims_[1];
  const std::int64_t z = index / strides_[2];
  return VoxelKey(static_cast<std::uint16_t>(origin_key_[0] + x),
                  static_cast<std::uint16_t>(origin_key_[1] + y),
                  static_cast<std::uint16_t>(origin_key_[2] + z));
}

Vec3 WorkspaceGrid::CenterAt(std::uint32_t index) const {
  // OctoMap's keyToCoord, as PartialModel::CenterOf.
  const VoxelKey key = KeyAt(index);
  Vec3 centre;
  for (int axis = 0; axis < 3; ++axis) {
    centre[axis] = (double(int(key[axis]) - 32768) + 0.5) * resolution_;
  }
  return centre;
}

bool WorkspaceGrid::InWorkspace(std::uint32_t index) const {
  const std::int64_t coords[3] = {index % dims_[0], (index / strides_[1]) % dims_[1],
                                  index / strides_[2]};
  for (int axis = 0; axis < 3; ++axis) {
    if (coords[axis] == 0 || coords[axis] == dims_[axis] - 1) return false;
  }
  return true;
}

namespace {

// Neighbour classes of an inner cell; the ring guarantees they exist.
auto GridNeighbourClass(const WorkspaceGrid& grid, std::uint32_t index) {
  return [&grid, index](int face) {
    std::int64_t offset = 0;
    for (int axis = 0; axis < 3; ++axis) {
      offset += internal::kFaceOffsets[face][axis] * grid.Stride(axis);
    }
    return grid.Class(static_cast<std::uint32_t>(std::int64_t(index) + offset));
  };
}

}  // namespace

bool WorkspaceGrid::IsVisibleUnknown(std::uint32_t index) const {
  return InWorkspace(index) &&
         internal::IsVisibleUnknown(class_[index], GridNeighbourClass(*this, index));
}

bool WorkspaceGrid::IsFrontierUnknown(std::uint32_t index) const {
  return InWorkspace(index) &&
         internal::IsFrontierUnknown(class_[index], GridNeighbourClass(*this, index));
}

std::optional<Vec3> WorkspaceGrid::Normal(std::uint32_t index) const {
  if (!InWorkspace(index)) return std::nullopt;
  return internal::FreeSpaceNormal(class_[index], GridNeighbourClass(*this, index));
}

std::vector<std::uint32_t> WorkspaceGrid::WorkspaceIndices() const {
  std::vector<std::uint32_t> indices;
  indices.reserve(std::size_t(dims_[0] - 2) * (dims_[1] - 2) * (dims_[2] - 2));
  for (int z = 1; z < dims_[2] - 1; ++z) {
    for (int y = 1; y < dims_[1] - 1; ++y) {
      for (int x = 1; x < dims_[0] - 1; ++x) {
        indices.push_back(static_cast<std::uint32_t>(x + y * strides_[1] + z * strides_[2]));
      }
    }
  }
  return indices;
}

}  // namespace vantage
