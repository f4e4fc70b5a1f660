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
  const Vec3 size = config.workspace.Size() / config.resolution;
  const double voxels = (size.array() + 1.0).prod();
  if (voxels > 256.0 * 256.0 * 256.0) {
    return Status::InvalidArgument("model.workspace holds " + Describe(voxels) +
                                   " voxels at this resolution; at most 256^3 are allowed");
  }
  return Status::Ok();
}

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
