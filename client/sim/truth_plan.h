// What a planner that knew the object could do with a synthesis method's candidates: from the same
// first view, each next view the candidate that sees the most of the visible surface not yet seen
// (greedy), and the fewest views any choice of them needs (exhaustive). Beside a metric's run it
// splits what is left into the view space's share and the metric's.
#pragma once

#include <cstdint>
#include <vector>

#include "reconstruction.h"

namespace vantage::sim_client {

// A set of samples, one bit each.
class SampleSet {
 public:
  explicit SampleSet(std::size_t samples) : words_((samples + 63) / 64, 0) {}
  void Insert(std::size_t sample);
  std::size_t Count() const;
  std::size_t CountNew(const SampleSet& other) const;  // what `other` adds to this set
  void Add(const SampleSet& other);

 private:
  std::vector<std::uint64_t> words_;
};

// The fewest views, `first` included, of which some choice of `candidates` holds at least
// `target` samples (searched exhaustively, with a bound); 0 when more than max_views are needed.
int FewestViews(const SampleSet& first, const std::vector<SampleSet>& candidates,
                std::size_t target, int max_views);

struct TruthPlan {
  // The greedy plan's coverage of the oracle-visible samples after each of config.max_views views
  // (a plan whose candidates have nothing more to show keeps its last value).
  std::vector<double> visible_coverage;
  // The fewest views, the first included, of which some choice of candidates covers `level` of
  // the visible samples; 0 when none of up to max_exhaustive_views does.
  int fewest_views = 0;
  double level = 0.95;
  std::size_t candidates = 0;
  double visible_share = 0;  // the share of all the samples that the oracle sees
  // The share of the visible samples that the first view and all the candidates see together.
  double candidates_cover = 0;
};

// For the free flyer, with config.oracle_voxels set, and a synthesis method whose candidates do
// not depend on the model (view_sphere, random), with the parameters the reconstruction's plans
// have (SynthesisParams).
StatusOr<TruthPlan> PlanWithTheTruth(const SimConfig& config, const sim::Mesh& mesh,
                                     int max_exhaustive_views, double level = 0.95);

}  // namespace vantage::sim_client
