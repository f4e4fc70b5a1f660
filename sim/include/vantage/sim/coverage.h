// Ground truth for reconstruction quality: area-weighted samples of the true surface, and the
// share of them that the reconstruction covers.
#pragma once

#include <cstdint>
#include <vector>

#include "vantage/sim/mesh.h"

namespace vantage::sim {

// `count` points uniformly distributed over the mesh surface (triangles chosen by area), seeded.
std::vector<Vec3> SampleSurface(const Mesh& mesh, std::size_t count, std::uint64_t seed = 1);

// The fraction of `samples` that lie within `tolerance` of some point of `reconstructed` (for
// example the centres of the occupied voxels). 0 when reconstructed is empty.
double Coverage(const std::vector<Vec3>& samples, const std::vector<Vec3>& reconstructed,
                double tolerance);

// The indices of the samples that lie within `tolerance` of some point of `points`, ascending.
std::vector<std::size_t> IndicesNear(const std::vector<Vec3>& samples,
                                     const std::vector<Vec3>& points, double tolerance);

// The samples that lie within `tolerance` of some point of `points`, in their order.
std::vector<Vec3> SamplesNear(const std::vector<Vec3>& samples, const std::vector<Vec3>& points,
                              double tolerance);

}  // namespace vantage::sim
