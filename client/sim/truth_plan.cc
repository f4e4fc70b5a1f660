#include "truth_plan.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>

#include "vantage/registry.h"
#include "vantage/sim/coverage.h"
#include "visible_surface.h"

namespace vantage::sim_client {

void SampleSet::Insert(std::size_t sample) {
  words_[sample / 64] |= std::uint64_t{1} << (sample % 64);
}

std::size_t SampleSet::Count() const {
  std::size_t count = 0;
  for (const std::uint64_t word : words_) count += std::size_t(std::popcount(word));
  return count;
}

std::size_t SampleSet::CountNew(const SampleSet& other) const {
  std::size_t count = 0;
  for (std::size_t i = 0; i < words_.size(); ++i) {
    count += std::size_t(std::popcount(other.words_[i] & ~words_[i]));
  }
  return count;
}

void SampleSet::Add(const SampleSet& other) {
  for (std::size_t i = 0; i < words_.size(); ++i) words_[i] |= other.words_[i];
}

namespace {

// Whether `picks` more of the candidates ordered[from..] bring `covered` to `target` samples. A
// candidate adds at most what it adds to the first view (coverage is submodular), so the sum of
// the next gains bounds every branch.
bool CanReach(const SampleSet& covered, std::size_t count, std::size_t target, int picks,
              std::size_t from, const std::vector<std::size_t>& ordered,
              const std::vector<std::size_t>& gains, const std::vector<SampleSet>& candidates) {
  if (count >= target) return true;
  if (picks == 0) return false;
  for (std::size_t j = from; j + std::size_t(picks) <= ordered.size(); ++j) {
    std::size_t bound = count;
    for (int p = 0; p < picks; ++p) bound += gains[ordered[j + std::size_t(p)]];
    if (bound < target) return false;  // the later candidates add still less
    SampleSet next = covered;
    const std::size_t added = covered.CountNew(candidates[ordered[j]]);
    next.Add(candidates[ordered[j]]);
    if (CanReach(next, count + added, target, picks - 1, j + 1, ordered, gains, candidates)) {
      return true;
    }
  }
  return false;
}

// The visible samples each view's hits cover.
SampleSet CoveredBy(const sim::RangeSimulator& simulator, const Sensor& sensor, const Pose& view,
                    const std::vector<Vec3>& visible, const SimConfig& config) {
  SampleSet set(visible.size());
  const std::vector<Vec3> centres = HitVoxelCentres(simulator, sensor, {view}, config.resolution);
  for (const std::size_t i : sim::IndicesNear(visible, centres, CoverageTolerance(config))) {
    set.Insert(i);
  }
  return set;
}

// Greedy: each next view the candidate that adds the most (the first of equals); once none adds
// anything the curve keeps its last value.
std::vector<double> GreedyCurve(const SampleSet& first, const std::vector<SampleSet>& candidates,
                                double samples, int views) {
  const double total = std::max(1.0, samples);
  SampleSet covered = first;
  std::size_t count = covered.Count();
  std::vector<double> curve = {double(count) / total};
  while (int(curve.size()) < views) {
    std::size_t best = candidates.size(), best_gain = 0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const std::size_t gain = covered.CountNew(candidates[i]);
      if (gain > best_gain) best = i, best_gain = gain;
    }
    if (best < candidates.size()) covered.Add(candidates[best]), count += best_gain;
    curve.push_back(double(count) / total);
  }
  return curve;
}

struct Views {
  Pose first;
  std::vector<Pose> candidates;
};

// The run's first view, and the synthesis method's candidates (on an empty model: they do not
// depend on it).
StatusOr<Views> ViewsOf(const SimConfig& config, const sim::Mesh& mesh) {
  const SessionConfig session = MakeSessionConfig(config, mesh);
  StatusOr<std::shared_ptr<const Robot>> robot = MakeRobot(session.robot);
  if (!robot.ok()) return robot.status();
  StatusOr<PartialModel> model = PartialModel::Create(session.model);
  if (!model.ok()) return model.status();
  StatusOr<std::unique_ptr<SynthesisMethod>> method =
      MakeSynthesisMethod(config.synthesis, SynthesisParams(config));
  if (!method.ok()) return method.status();
  const Sensor sensor(session.sensor);
  const WorkspaceGrid grid(*model);
  const SynthesisContext context{*model, grid, sensor, **robot, session.model.workspace.Center()};
  StatusOr<std::vector<Pose>> poses = (*method)->Generate(context, {});
  if (!poses.ok()) return poses.status();
  StatusOr<View> initial = InitialView(config, session, **robot);
  if (!initial.ok()) return initial.status();
  return Views{initial->sensor_pose, std::move(*poses)};
}

}  // namespace

int FewestViews(const SampleSet& first, const std::vector<SampleSet>& candidates,
                std::size_t target, int max_views) {
  const std::size_t count = first.Count();
  if (count >= target) return 1;
  std::vector<std::size_t> gains(candidates.size()), ordered(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) gains[i] = first.CountNew(candidates[i]);
  std::iota(ordered.begin(), ordered.end(), 0);
  std::stable_sort(ordered.begin(), ordered.end(),
                   [&](std::size_t a, std::size_t b) { return gains[a] > gains[b]; });
  for (int views = 2; views <= max_views; ++views) {
    if (CanReach(first, count, target, views - 1, 0, ordered, gains, candidates)) return views;
  }
  return 0;
}

StatusOr<TruthPlan> PlanWithTheTruth(const SimConfig& config, const sim::Mesh& mesh,
                                     int max_exhaustive_views, double level) {
  if (config.robot.kind != RobotKind::kFreeFlyer || !config.oracle_voxels) {
    return Status::InvalidArgument(
        "the plan with the truth is the free flyer's, against the oracle-visible surface");
  }
  if (config.synthesis != "view_sphere" && config.synthesis != "random") {
    return Status::InvalidArgument(
        "the plan with the truth takes the candidates of view_sphere or "
        "random (which do not depend on the model), not " +
        config.synthesis);
  }
  StatusOr<Views> views = ViewsOf(config, mesh);
  if (!views.ok()) return views.status();
  const Sensor sensor(MakeSessionConfig(config, mesh).sensor);
  const SimScene scene = MakeScene(mesh, config.robot, config.obstacles);
  const sim::RangeSimulator simulator(scene.mesh);
  const std::vector<Vec3> samples = CoverageSamples(config, mesh, scene, nullptr);
  const std::vector<Vec3> visible =
      sim::SamplesNear(samples, *config.oracle_voxels, CoverageTolerance(config));
  std::vector<SampleSet> candidates;
  for (const Pose& pose : views->candidates) {
    candidates.push_back(CoveredBy(simulator, sensor, pose, visible, config));
  }
  TruthPlan plan;
  plan.level = level;
  plan.candidates = candidates.size();
  plan.visible_share = samples.empty() ? 0.0 : double(visible.size()) / double(samples.size());
  const SampleSet first = CoveredBy(simulator, sensor, views->first, visible, config);

  plan.visible_coverage = GreedyCurve(first, candidates, double(visible.size()), config.max_views);
  SampleSet all = first;
  for (const SampleSet& candidate : candidates) all.Add(candidate);
  plan.candidates_cover = double(all.Count()) / std::max<double>(1.0, double(visible.size()));
  const auto target = std::size_t(std::ceil(level * double(visible.size()) - 1e-9));
  plan.fewest_views = FewestViews(first, candidates, target, max_exhaustive_views);
  return plan;
}

}  // namespace vantage::sim_client
