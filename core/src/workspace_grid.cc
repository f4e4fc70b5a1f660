#include "vantage/workspace_grid.h"

#include <octomap/octomap_utils.h>

#include <algorithm>

#include "model_internal.h"
#include "neighbourhood.h"
#include "vantage/metric.h"

namespace vantage {
namespace {

// Face-neighbour classes of an inner cell of a padded class array; the ring guarantees they exist.
auto NeighbourClass(const VoxelClass* classes, const std::int64_t strides[3], std::int64_t index) {
  return [classes, strides, index](int face) {
    std::int64_t offset = 0;
    for (int axis = 0; axis < 3; ++axis)
      offset += internal::kFaceOffsets[face][axis] * strides[axis];
    return classes[std::size_t(index + offset)];
  };
}

}  // namespace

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
  // A block that no leaf comes within a voxel of is unknown throughout, its neighbours too: it is
  // counted without a look; the others are counted when first asked for.
  for (int axis = 0; axis < 3; ++axis) {
    blocks_[axis] = (dims_[axis] - 2 + kBlockEdge - 1) / kBlockEdge;
  }
  block_counts_.resize(std::size_t(blocks_[0]) * blocks_[1] * blocks_[2]);
  for (int bz = 0; bz < blocks_[2]; ++bz) {
    for (int by = 0; by < blocks_[1]; ++by) {
      for (int bx = 0; bx < blocks_[0]; ++bx) {
        block_counts_[BlockOf(bx, by, bz)].unknown =
            std::uint64_t(BlockSpan(bx, 0)) * BlockSpan(by, 1) * BlockSpan(bz, 2);
      }
    }
  }
  block_stale_.assign(block_counts_.size(), 0);
  model.ForEachLeaf(padded, [&](const KeyBox& extent, float log_odds) {
    MarkStale(extent);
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
  return internal::SnapshotCells(workspace) *
             (sizeof(std::uint32_t) + sizeof(VoxelClass) + sizeof(std::uint8_t)) +
         8;
}

std::uint64_t WorkspaceCells::bytes() const {
  return palette_index_.capacity() * sizeof(std::uint32_t) + class_.capacity() +
         walk_class_.capacity() +
         palette_log_odds_.capacity() * (sizeof(float) + 2 * sizeof(double) + sizeof(VoxelClass));
}

std::uint32_t WorkspaceCells::PaletteEntry(float log_odds) {
  if (log_odds == last_log_odds_) return last_entry_;
  // try_emplace: emplace would make (and free) a node for a value already there.
  const auto [it, added] =
      palette_of_.try_emplace(log_odds, std::uint32_t(palette_log_odds_.size()));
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

std::optional<float> WorkspaceCells::LogOdds(const VoxelKey& key) const {
  std::int64_t index = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const int cell = int(key[axis]) - int(origin_key_[axis]);
    if (cell < 0 || cell >= dims_[axis]) return std::nullopt;
    index += cell * strides_[axis];
  }
  return palette_log_odds_[palette_index_[std::size_t(index)]];
}

void WorkspaceCells::Set(const VoxelKey& key, float log_odds) {
  std::int64_t index = 0;
  int cell[3];
  for (int axis = 0; axis < 3; ++axis) {
    cell[axis] = int(key[axis]) - int(origin_key_[axis]);
    if (cell[axis] < 0 || cell[axis] >= dims_[axis]) return;
    index += cell[axis] * strides_[axis];
  }
  const std::uint32_t entry = PaletteEntry(log_odds);
  palette_index_[std::size_t(index)] = entry;
  const VoxelClass voxel_class = palette_class_[entry];
  if (class_[std::size_t(index)] == voxel_class) return;
  class_[std::size_t(index)] = voxel_class;
  std::uint8_t& walk_class = walk_class_[std::size_t(index)];
  if (walk_class != kRingWalkClass) walk_class = std::uint8_t(voxel_class);
  MarkChanged(cell);
}

void WorkspaceCells::SetBox(const KeyBox& box, float log_odds) {
  int lo[3], hi[3];
  for (int axis = 0; axis < 3; ++axis) {
    lo[axis] = std::max(0, int(box.min[axis]) - int(origin_key_[axis]));
    hi[axis] = std::min(dims_[axis] - 1, int(box.max[axis]) - int(origin_key_[axis]));
    if (lo[axis] > hi[axis]) return;
  }
  const std::uint32_t entry = PaletteEntry(log_odds);
  const VoxelClass voxel_class = palette_class_[entry];
  bool changed = false;
  for (int z = lo[2]; z <= hi[2]; ++z) {
    for (int y = lo[1]; y <= hi[1]; ++y) {
      const std::size_t row = std::size_t(y * strides_[1] + z * strides_[2]);
      for (std::size_t index = row + std::size_t(lo[0]); index <= row + std::size_t(hi[0]);
           ++index) {
        palette_index_[index] = entry;
        if (class_[index] == voxel_class) continue;
        changed = true;
        class_[index] = voxel_class;
        if (walk_class_[index] != kRingWalkClass) walk_class_[index] = std::uint8_t(voxel_class);
      }
    }
  }
  if (!changed) return;
  // The box's blocks and its face-neighbours' (their visible and frontier flags).
  KeyBox extent;
  for (int axis = 0; axis < 3; ++axis) {
    extent.min[axis] = std::uint16_t(lo[axis] + int(origin_key_[axis]));
    extent.max[axis] = std::uint16_t(hi[axis] + int(origin_key_[axis]));
  }
  MarkStale(extent);
}

std::size_t WorkspaceCells::BlockOf(int bx, int by, int bz) const {
  return std::size_t(bx) +
         std::size_t(blocks_[0]) * (std::size_t(by) + std::size_t(blocks_[1]) * std::size_t(bz));
}

int WorkspaceCells::BlockSpan(int block, int axis) const {
  const int lo = 1 + block * kBlockEdge;
  return std::min(lo + kBlockEdge, dims_[axis] - 1) - lo;
}

void WorkspaceCells::MarkStale(const KeyBox& extent) {
  // The extent's cells and their face-neighbours, within the workspace.
  int lo[3], hi[3];
  for (int axis = 0; axis < 3; ++axis) {
    lo[axis] = std::max(1, int(extent.min[axis]) - int(origin_key_[axis]) - 1);
    hi[axis] = std::min(dims_[axis] - 2, int(extent.max[axis]) - int(origin_key_[axis]) + 1);
    if (lo[axis] > hi[axis]) return;
  }
  for (int bz = (lo[2] - 1) / kBlockEdge; bz <= (hi[2] - 1) / kBlockEdge; ++bz) {
    for (int by = (lo[1] - 1) / kBlockEdge; by <= (hi[1] - 1) / kBlockEdge; ++by) {
      for (int bx = (lo[0] - 1) / kBlockEdge; bx <= (hi[0] - 1) / kBlockEdge; ++bx) {
        block_stale_[BlockOf(bx, by, bz)] = 1;
      }
    }
  }
}

void WorkspaceCells::MarkChanged(const int cell[3]) {
  // Workspace voxel v (padded cell v + 1) is in block v / kBlockEdge on each axis.
  const auto stale = [&](int x, int y, int z) {
    if (x < 1 || y < 1 || z < 1 || x > dims_[0] - 2 || y > dims_[1] - 2 || z > dims_[2] - 2) return;
    block_stale_[BlockOf((x - 1) / kBlockEdge, (y - 1) / kBlockEdge, (z - 1) / kBlockEdge)] = 1;
  };
  stale(cell[0], cell[1], cell[2]);
  bool inside_its_block = true;
  for (int axis = 0; axis < 3; ++axis) {
    const int local = (cell[axis] - 1) % kBlockEdge;
    inside_its_block = inside_its_block && cell[axis] >= 1 && local != 0 &&
                       local != kBlockEdge - 1 && cell[axis] < dims_[axis] - 2;
  }
  if (inside_its_block) return;  // its neighbours share its block
  for (const auto& offset : internal::kFaceOffsets) {
    stale(cell[0] + offset[0], cell[1] + offset[1], cell[2] + offset[2]);
  }
}

void WorkspaceCells::CountBlock(std::size_t block, ClassCounts* counts) const {
  const int bx = int(block % std::size_t(blocks_[0]));
  const int by = int(block / std::size_t(blocks_[0]) % std::size_t(blocks_[1]));
  const int bz = int(block / (std::size_t(blocks_[0]) * std::size_t(blocks_[1])));
  const int lo[3] = {1 + bx * kBlockEdge, 1 + by * kBlockEdge, 1 + bz * kBlockEdge};
  int hi[3];
  for (int axis = 0; axis < 3; ++axis) hi[axis] = std::min(lo[axis] + kBlockEdge, dims_[axis] - 1);
  *counts = ClassCounts{};
  for (int z = lo[2]; z < hi[2]; ++z) {
    for (int y = lo[1]; y < hi[1]; ++y) {
      std::int64_t index = lo[0] + y * strides_[1] + z * strides_[2];
      for (int x = lo[0]; x < hi[0]; ++x, ++index) {
        switch (class_[std::size_t(index)]) {
          case VoxelClass::kOccupied:
            ++counts->occupied;
            break;
          case VoxelClass::kFree:
            ++counts->free;
            break;
          case VoxelClass::kUnknown: {
            ++counts->unknown;
            const auto neighbour = NeighbourClass(class_.data(), strides_, index);
            if (internal::IsVisibleUnknown(VoxelClass::kUnknown, neighbour)) {
              ++counts->visible_unknown;
              if (internal::HasFaceNeighbour(neighbour, VoxelClass::kOccupied)) {
                ++counts->frontier_unknown;
              }
            }
            break;
          }
        }
      }
    }
  }
}

WorkspaceCells::ClassCounts WorkspaceCells::Counts() const {
  const std::lock_guard<std::mutex> lock(counts_mutex_.mutex);
  ClassCounts total;
  for (std::size_t block = 0; block < block_counts_.size(); ++block) {
    if (block_stale_[block] != 0) {
      CountBlock(block, &block_counts_[block]);
      block_stale_[block] = 0;
    }
    const ClassCounts& counts = block_counts_[block];
    total.occupied += counts.occupied;
    total.free += counts.free;
    total.unknown += counts.unknown;
    total.visible_unknown += counts.visible_unknown;
    total.frontier_unknown += counts.frontier_unknown;
  }
  return total;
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

bool WorkspaceGrid::IsVisibleUnknown(std::uint32_t index) const {
  return InWorkspace(index) &&
         internal::IsVisibleUnknown(class_[index], NeighbourClass(class_, strides_, index));
}

bool WorkspaceGrid::IsFrontierUnknown(std::uint32_t index) const {
  return InWorkspace(index) &&
         internal::IsFrontierUnknown(class_[index], NeighbourClass(class_, strides_, index));
}

std::optional<Vec3> WorkspaceGrid::Normal(std::uint32_t index) const {
  if (!InWorkspace(index)) return std::nullopt;
  return internal::FreeSpaceNormal(class_[index], NeighbourClass(class_, strides_, index));
}

}  // namespace vantage
