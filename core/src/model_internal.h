// What the partial model's files (partial_model.cc, model_config.cc, scan_integration.cc) share
// besides the OctoMap conversions (octomap_keys.h).
#pragma once

#include <cstdint>
#include <string>

#include "vantage/partial_model.h"

namespace vantage::internal {

// The addressable range of a 16-level tree is +-32768 voxels around the origin. A workspace, a
// sensor origin and a scan's points stay within +-kAddressableVoxels, clear of the range's edge,
// so that every ray's keys exist.
inline constexpr double kAddressableVoxels = 32000.0;
// That range in metres at `resolution`.
inline double AddressableHalfRange(double resolution) { return resolution * kAddressableVoxels; }

// The keys of the workspace voxels (those whose centres lie in the box), as OctoMap's coordToKey
// finds them; the configuration's workspace must lie in the addressable range.
KeyBox WorkspaceKeys(const PartialModelConfig& config);

// A workspace's snapshot holds its voxels and a one-voxel ring, indexed by 32 bits, with 16 to
// spare for the fast engine's tail.
inline constexpr std::uint64_t kMaxSnapshotCells = (std::uint64_t(1) << 32) - 16;
std::uint64_t SnapshotCells(const KeyBox& workspace);

// A number for a message, as an ostream prints it.
std::string Describe(double value);

}  // namespace vantage::internal
