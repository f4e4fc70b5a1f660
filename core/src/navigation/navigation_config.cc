// The navigation map's configuration: its defaults, checks and the octree settings it makes.
#include <cmath>
#include <string>

#include "vantage/navigation.h"

namespace vantage {
namespace {

std::string Number(double value) {
  std::string text = std::to_string(value);
  while (text.size() > 1 && text.back() == '0') text.pop_back();
  if (!text.empty() && text.back() == '.') text.pop_back();
  return text;
}

}  // namespace

const char* UnknownSpaceName(UnknownSpace unknown) {
  return unknown == UnknownSpace::kFree ? "free" : "obstacle";
}

StatusOr<UnknownSpace> UnknownSpaceFromName(const std::string& name) {
  if (name == "obstacle" || name == "strict") return UnknownSpace::kObstacle;
  if (name == "free" || name == "optimistic") return UnknownSpace::kFree;
  return Status::InvalidArgument("navigation.unknown must be one of: obstacle, free; got '" +
                                 name.substr(0, 40) + "'");
}

const char* ReachabilityName(Reachability reachability) {
  switch (reachability) {
    case Reachability::kReachable:
      return "reachable";
    case Reachability::kOutsideMap:
      return "outside the navigation box";
    case Reachability::kOccupied:
      return "inside occupied space";
    case Reachability::kUnknown:
      return "inside unknown space";
    case Reachability::kTooClose:
      return "closer to an obstacle than the body radius";
    case Reachability::kNoPath:
      return "no path through free space leads there";
    case Reachability::kInCollision:
      return "every arm state for it puts a link in occupied or unknown space";
  }
  return "unknown reason";
}

double NavigationResolution(const NavigationConfig& config, double model_resolution) {
  return config.resolution > 0 ? config.resolution : 4 * model_resolution;
}

Box NavigationBox(const NavigationConfig& config, const Box& position_limits) {
  return config.box.value_or(position_limits);
}

Status ValidateNavigationConfig(const NavigationConfig& config, double model_resolution,
                                const Box& position_limits) {
  if (!config.enabled) return Status::Ok();
  if (!(config.resolution >= 0) || !std::isfinite(config.resolution)) {
    return Status::InvalidArgument("navigation.resolution must be >= 0 (0: 4x the model's), got " +
                                   Number(config.resolution));
  }
  const double resolution = NavigationResolution(config, model_resolution);
  if (resolution < 0.001 || resolution > 1) {
    return Status::InvalidArgument("navigation.resolution must be in [0.001, 1] m, got " +
                                   Number(resolution));
  }
  const Box box = NavigationBox(config, position_limits);
  for (int axis = 0; axis < 3; ++axis) {
    if (!std::isfinite(box.min[axis]) || !std::isfinite(box.max[axis]) ||
        !(box.min[axis] < box.max[axis])) {
      return Status::InvalidArgument("navigation.box must have min < max on every axis");
    }
    if (std::abs(box.min[axis]) > 30000 * resolution ||
        std::abs(box.max[axis]) > 30000 * resolution) {
      return Status::InvalidArgument("navigation.box must lie within +-" +
                                     Number(30000 * resolution) + " m at navigation.resolution " +
                                     Number(resolution) + " m (OctoMap's key range)");
    }
  }
  const Vec3 cells = box.Size() / resolution;
  const double total = (cells.x() + 3) * (cells.y() + 3) * (cells.z() + 3);
  if (total > double(kMaxNavigationCells)) {
    return Status::InvalidArgument("navigation.box at navigation.resolution " + Number(resolution) +
                                   " m holds " + std::to_string(std::uint64_t(total)) +
                                   " cells, more than " + std::to_string(kMaxNavigationCells) +
                                   ": make the box smaller or the resolution coarser");
  }
  if (!(config.link_radius > 0) || config.link_radius > 1) {
    return Status::InvalidArgument("navigation.link_radius must be in (0, 1] m, got " +
                                   Number(config.link_radius));
  }
  if (!(config.body_radius >= 0) || config.body_radius > 10) {
    return Status::InvalidArgument("navigation.body_radius must be in [0, 10] m, got " +
                                   Number(config.body_radius));
  }
  if (!(config.clearing_radius >= 0) || config.clearing_radius > 100) {
    return Status::InvalidArgument("navigation.clearing_radius must be in [0, 100] m, got " +
                                   Number(config.clearing_radius));
  }
  if (!(config.path_time_limit_s > 0) || config.path_time_limit_s > 60) {
    return Status::InvalidArgument("navigation.path_time_limit_s must be in (0, 60] s, got " +
                                   Number(config.path_time_limit_s));
  }
  return Status::Ok();
}

NavigationQuery MakeNavigationQuery(const NavigationConfig& config,
                                    std::optional<UnknownSpace> unknown,
                                    std::optional<Vec3> clearing_centre) {
  NavigationQuery query;
  query.body_radius = config.body_radius;
  query.unknown = unknown.value_or(config.unknown);
  query.clearing_centre = clearing_centre;
  query.clearing_radius = config.clearing_radius;
  return query;
}

PartialModelConfig NavigationModelConfig(const NavigationConfig& config,
                                         const PartialModelConfig& model,
                                         const Box& position_limits) {
  PartialModelConfig navigation = model;
  navigation.resolution = NavigationResolution(config, model.resolution);
  navigation.workspace = NavigationBox(config, position_limits);
  navigation.integration_region = IntegrationRegion::kWorkspace;
  // Obstacles that move must clear: the navigation map keeps OctoMap's update.
  navigation.surface_update = SurfaceUpdate::kOctomap;
  return navigation;
}

}  // namespace vantage
