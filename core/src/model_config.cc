// The model's configuration: its checks, and the file formats by name.
#include <cmath>
#include <sstream>
#include <string>

#include "model_internal.h"
#include "vantage/partial_model.h"

namespace vantage {
namespace internal {

std::string Describe(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace internal

using internal::Describe;

namespace {

Status CheckRange(const std::string& field, double value, double lo, double hi, bool lo_open) {
  const bool below = lo_open ? !(value > lo) : !(value >= lo);
  if (!std::isfinite(value) || below || value > hi) {
    return Status::InvalidArgument(field + " must be in " + (lo_open ? "(" : "[") + Describe(lo) +
                                   ", " + Describe(hi) + "], got " + Describe(value));
  }
  return Status::Ok();
}

}  // namespace

Status ValidateModelConfig(const PartialModelConfig& config) {
  VANTAGE_RETURN_IF_ERROR(CheckRange("model.resolution", config.resolution, 0.0, 10.0, true));
  VANTAGE_RETURN_IF_ERROR(ValidateBox(config.workspace, "model.workspace"));
  VANTAGE_RETURN_IF_ERROR(CheckRange("model.prob_hit", config.prob_hit, 0.5, 1.0, true));
  if (config.prob_hit >= 1.0) {
    return Status::InvalidArgument("model.prob_hit must be < 1, got " + Describe(config.prob_hit));
  }
  VANTAGE_RETURN_IF_ERROR(CheckRange("model.prob_miss", config.prob_miss, 0.0, 0.5, true));
  if (config.prob_miss >= 0.5) {
    return Status::InvalidArgument("model.prob_miss must be < 0.5, got " +
                                   Describe(config.prob_miss));
  }
  VANTAGE_RETURN_IF_ERROR(CheckRange("model.clamp_min", config.clamp_min, 0.0, 0.5, true));
  VANTAGE_RETURN_IF_ERROR(CheckRange("model.clamp_max", config.clamp_max, 0.5, 1.0, false));
  if (config.clamp_max >= 1.0) {
    return Status::InvalidArgument("model.clamp_max must be < 1, got " +
                                   Describe(config.clamp_max));
  }
  VANTAGE_RETURN_IF_ERROR(
      CheckRange("model.unknown_min", config.band.unknown_min, 0.0, 0.5, false));
  VANTAGE_RETURN_IF_ERROR(
      CheckRange("model.unknown_max", config.band.unknown_max, 0.5, 1.0, false));
  // The workspace lies within the tree's addressable range (model_internal.h).
  const double half_range = internal::AddressableHalfRange(config.resolution);
  const Vec3 limit = Vec3::Constant(half_range);
  if ((config.workspace.min.array() <= -limit.array()).any() ||
      (config.workspace.max.array() >= limit.array()).any()) {
    return Status::InvalidArgument("model.workspace must lie within +-" + Describe(half_range) +
                                   " m at resolution " + Describe(config.resolution));
  }
  if ((config.workspace.Size().array() < config.resolution).any()) {
    return Status::InvalidArgument("model.workspace must be at least one voxel (" +
                                   Describe(config.resolution) + " m) on each side");
  }
  const KeyBox keys = internal::WorkspaceKeys(config);
  if (internal::SnapshotCells(keys) > internal::kMaxSnapshotCells) {
    return Status::InvalidArgument(
        "model.workspace holds " + std::to_string(keys.VoxelCount()) +
        " voxels at this resolution; with its one-voxel ring a workspace may hold at most " +
        std::to_string(internal::kMaxSnapshotCells) +
        " (about 1625^3: its snapshot's cells are indexed by 32 bits); use a coarser "
        "model.resolution or a smaller model.workspace");
  }
  return Status::Ok();
}

namespace internal {

KeyBox WorkspaceKeys(const PartialModelConfig& config) {
  // OctoMap's coordToKey: floor(coordinate / resolution) from the middle of the key range.
  const double factor = 1.0 / config.resolution;
  const double half = 0.5 * config.resolution;
  const auto key = [&](double coordinate) {
    return static_cast<std::uint16_t>(int(std::floor(factor * coordinate)) + 32768);
  };
  KeyBox box;
  for (int axis = 0; axis < 3; ++axis) {
    box.min[axis] = key(config.workspace.min[axis] + half);
    box.max[axis] = key(config.workspace.max[axis] - half);
  }
  return box;
}

std::uint64_t SnapshotCells(const KeyBox& workspace) {
  std::uint64_t cells = 1;
  for (int axis = 0; axis < 3; ++axis) {
    cells *= std::uint64_t(workspace.max[axis] - workspace.min[axis]) + 3;
  }
  return cells;
}

}  // namespace internal

const char* SurfaceUpdateName(SurfaceUpdate update) {
  return update == SurfaceUpdate::kOctomap ? "octomap" : "keep";
}

StatusOr<SurfaceUpdate> SurfaceUpdateFromName(const std::string& name) {
  if (name == "keep") return SurfaceUpdate::kKeep;
  if (name == "octomap") return SurfaceUpdate::kOctomap;
  return Status::InvalidArgument("model.surface_update must be one of: keep, octomap; got '" +
                                 name + "'");
}

StatusOr<ModelFormat> ModelFormatFromName(const std::string& name) {
  if (name == "bt" || name == ".bt") return ModelFormat::kBinary;
  if (name == "ot" || name == ".ot") return ModelFormat::kFull;
  return Status::InvalidArgument("format must be one of: bt, ot; got '" + name + "'");
}

}  // namespace vantage
