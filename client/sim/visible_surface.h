// What of an object's surface counts: its samples (less those resting on a table), and what a
// robot's whole view space can see at all (reachable views, or an oracle of many views), so that
// a plan's loss splits into what no view sees and what the plan missed.
#pragma once

#include <cstddef>
#include <vector>

#include "reconstruction.h"
#include "vantage/sim/range_simulator.h"

namespace vantage::sim_client {

// The object's surface samples (config.coverage_samples of them, seeded by config.seed), less
// those within a voxel of the table top: below the workspace (and resting on the table, most of
// them), no model holds them. `dropped` (may be null) is how many were left out.
std::vector<Vec3> CoverageSamples(const SimConfig& config, const sim::Mesh& mesh,
                                  const SimScene& scene, std::size_t* dropped);

// Every hit of the views as the centre of its voxel (at `resolution`), as the model's occupied
// voxels would hold it.
std::vector<Vec3> HitVoxelCentres(const sim::RangeSimulator& simulator, const Sensor& sensor,
                                  const std::vector<Pose>& views, double resolution);

// How near a model's voxel centre a sample must be to count as covered: coverage_tolerance, or
// the resolution.
double CoverageTolerance(const SimConfig& config);

// The share of the object's surface (its samples off the table) that at least one of `views`
// reachable views sees: the state_space synthesis's draws (its parameters from config, seeded by
// config.seed) for an arm or a turntable, the view sphere's for the free flyer. An upper bound, up
// to sampling, of what any plan can cover with this robot.
struct ReachableFigures {
  double coverage = 0;
  std::size_t views = 0;  // the reachable views used (a lattice or the draws may give fewer)
};
StatusOr<ReachableFigures> ReachableCoverage(const SimConfig& config, const sim::Mesh& mesh,
                                             std::size_t views);

// The oracle for a free flyer: `views_per_radius` views on each sphere of `radii` (m) about the
// object centre (a Fibonacci lattice, the whole sphere), each looking at the centre.
struct OracleConfig {
  std::vector<double> radii = {0.6, 1.0, 1.4};
  std::size_t views_per_radius = 1000;
};

// The centres of the voxels (at config.resolution) that the oracle's views hit on the object: the
// surface the whole view space sees at all.
StatusOr<std::vector<Vec3>> OracleVisibleVoxels(const SimConfig& config, const sim::Mesh& mesh,
                                                const OracleConfig& oracle);

// The samples some view could cover: sim::SamplesNear(samples, OracleVisibleVoxels(...),
// tolerance).

}  // namespace vantage::sim_client
