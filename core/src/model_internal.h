// What the partial model's files (partial_model.cc, model_config.cc, scan_integration.cc) share
// besides the OctoMap conversions (octomap_keys.h).
#pragma once

#include <string>

namespace vantage::internal {

// The addressable range of a 16-level tree is +-32768 voxels around the origin. A workspace, a
// sensor origin and a scan's points stay within +-kAddressableVoxels, clear of the range's edge,
// so that every ray's keys exist.
inline constexpr double kAddressableVoxels = 32000.0;
// That range in metres at `resolution`.
inline double AddressableHalfRange(double resolution) { return resolution * kAddressableVoxels; }

// A number for a message, as an ostream prints it.
std::string Describe(double value);

}  // namespace vantage::internal
