#include "vantage/workspace_grid.h"

#include <octomap/octomap_utils.h>

#include <unordered_map>

#include "neighbourhood.h"
#include "vantage/metric.h"

namespace vantage {

WorkspaceGrid::WorkspaceGrid(const PartialModel& model)
    : model_(&model), resolution_(model.resolution()) {
  const KeyBox& box = model.workspace_keys();
  const OccupancyBand& band = model.config().band;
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
  std::unordered_map<float, std::uint32_t> palette_of;
  const auto entry = [&](float log_odds) {
    const auto [it, added] = palette_of.emplace(log_odds, std::uint32_t(palette_log_odds_.size()));
    if (added) {
      const double probability = octomap::probability(log_odds);
      palette_log_odds_.push_back(log_odds);
      palette_probability_.push_back(probability);
      palette_entropy_.push_back(vantage::Entropy(probability));
    }
    return it->second;
  };
  entry(0.0f);
  palette_index_.assign(cells, 0);
  class_.assign(cells, band.Classify(0.5));
  model.ForEachLeaf(padded, [&](const KeyBox& extent, float log_odds) {
    const std::uint32_t palette = entry(log_odds);
    const VoxelClass voxel_class = band.Classify(palette_probability_[palette]);
    for (int z = extent.min[2]; z <= extent.max[2]; ++z) {
      for (int y = extent.min[1]; y <= extent.max[1]; ++y) {
        VoxelKey key(extent.min[0], static_cast<std::uint16_t>(y), static_cast<std::uint16_t>(z));
        std::uint32_t index = Index(key);
        for (int x = extent.min[0]; x <= extent.max[0]; ++x, ++index) {
          palette_index_[index] = palette;
          class_[index] = voxel_class;
        }
      }
    }
  });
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
