// The set-cover selection (Selection::kSetCover): the top_k views that together see the most of
// what is unknown, as a maximum-coverage problem solved exactly by GLPK's branch and bound (the
// greedy solution given as its first incumbent), within a time limit.
#include <glpk.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "planner_internal.h"

namespace vantage::internal {
namespace {

// What the candidates see, by group: the voxels seen by exactly the same candidates are one group,
// weighed by their sum, so the problem's size follows how the views overlap, not the voxels.
struct Coverage {
  std::vector<double> group_weight;
  std::vector<std::vector<std::uint32_t>> groups_of_view;  // ascending
  std::vector<std::vector<std::uint32_t>> views_of_group;
};

// The elements one view covers: fig's are the unknown voxels its rays touch, weighed by their
// entropy; vuv's the first unknown voxel of each ray, weighing 1. Calls add(index, weight).
template <typename Add>
void ForEachElement(const ViewTrace& trace, const WorkspaceGrid& grid, bool first_per_ray,
                    Add&& add) {
  for (const TracedRay& ray : trace.rays) {
    for (std::uint32_t i = ray.begin; i < ray.end; ++i) {
      const TracedVoxel& voxel = trace.voxels[i];
      if (voxel.voxel_class != VoxelClass::kUnknown) continue;
      add(voxel.index, first_per_ray ? 1.0 : grid.Entropy(voxel.index));
      if (first_per_ray) break;
    }
  }
}

StatusOr<Coverage> BuildCoverage(const WorkspaceGrid& grid, const VisibilityEngine& engine,
                                 bool first_per_ray, const std::vector<ScoredView>& views,
                                 const StopCheck& stop, PlanScratch& scratch) {
  const std::size_t n = views.size();
  const std::size_t words = (n + 63) / 64;
  std::unordered_map<std::uint32_t, std::uint32_t> cell_of;  // voxel index -> touched cell
  std::vector<std::uint64_t> signatures;                     // words per touched cell
  std::vector<double> weights;
  for (std::size_t view = 0; view < n; ++view) {
    const auto add = [&](std::uint32_t index, double weight) {
      const auto [it, added] = cell_of.try_emplace(index, std::uint32_t(weights.size()));
      if (added) {
        weights.push_back(weight);
        signatures.resize(signatures.size() + words, 0);
      }
      signatures[it->second * words + view / 64] |= std::uint64_t(1) << (view % 64);
    };
    if (!engine.TraceInChunks(
            views[view].view.sensor_pose, &scratch.trace, stop ? &stop : nullptr,
            [&](const ViewTrace& chunk) { ForEachElement(chunk, grid, first_per_ray, add); })) {
      return TraceStopStatus(scratch.trace, stop);
    }
  }
  // Cells with one signature become one group.
  std::vector<std::uint32_t> cells(weights.size());
  std::iota(cells.begin(), cells.end(), 0u);
  const auto signature = [&](std::uint32_t cell) { return signatures.data() + cell * words; };
  std::sort(cells.begin(), cells.end(), [&](std::uint32_t a, std::uint32_t b) {
    return std::lexicographical_compare(signature(a), signature(a) + words, signature(b),
                                        signature(b) + words);
  });
  Coverage coverage;
  coverage.groups_of_view.resize(n);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::uint64_t* bits = signature(cells[i]);
    if (i > 0 && std::equal(bits, bits + words, signature(cells[i - 1]))) {
      coverage.group_weight.back() += weights[cells[i]];
      continue;
    }
    const auto group = std::uint32_t(coverage.group_weight.size());
    coverage.group_weight.push_back(weights[cells[i]]);
    coverage.views_of_group.emplace_back();
    for (std::size_t view = 0; view < n; ++view) {
      if ((bits[view / 64] >> (view % 64)) & 1) {
        coverage.groups_of_view[view].push_back(group);
        coverage.views_of_group.back().push_back(std::uint32_t(view));
      }
    }
  }
  return coverage;
}

// What `view` adds to the groups covered so far.
double Gain(const Coverage& coverage, std::uint32_t view, const std::vector<bool>& covered) {
  double gain = 0;
  for (std::uint32_t group : coverage.groups_of_view[view]) {
    if (!covered[group]) gain += coverage.group_weight[group];
  }
  return gain;
}

struct Pick {
  std::uint32_t view;
  double gain;  // its marginal gain given the picks before it
};

// Greedy over `candidates`: at most k of them, each the one that adds the most, in the order
// taken; it ends early where nothing adds anything.
std::vector<Pick> GreedyOrder(const Coverage& coverage,
                              const std::vector<std::uint32_t>& candidates, std::size_t k) {
  std::vector<bool> covered(coverage.group_weight.size(), false), taken(candidates.size(), false);
  std::vector<Pick> picks;
  while (picks.size() < k) {
    Pick best{0, 0.0};
    std::size_t best_at = candidates.size();
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (taken[i]) continue;
      const double gain = Gain(coverage, candidates[i], covered);
      if (gain > best.gain) best = {candidates[i], gain}, best_at = i;
    }
    if (best_at == candidates.size()) break;
    taken[best_at] = true;
    for (std::uint32_t group : coverage.groups_of_view[best.view]) covered[group] = true;
    picks.push_back(best);
  }
  return picks;
}

std::vector<std::uint32_t> ViewsOf(const std::vector<Pick>& picks) {
  std::vector<std::uint32_t> views;
  for (const Pick& pick : picks) views.push_back(pick.view);
  return views;
}

double CoverValue(const Coverage& coverage, const std::vector<std::uint32_t>& views) {
  std::vector<bool> covered(coverage.group_weight.size(), false);
  double value = 0;
  for (std::uint32_t view : views) {
    for (std::uint32_t group : coverage.groups_of_view[view]) {
      if (!covered[group]) covered[group] = true, value += coverage.group_weight[group];
    }
  }
  return value;
}

struct SearchState {
  const StopCheck* stop;
  const std::vector<double>* incumbent;  // 1-based column values of the greedy solution
};

void OnSearchEvent(glp_tree* tree, void* info) {
  const auto* state = static_cast<const SearchState*>(info);
  if (*state->stop && !(*state->stop)().ok()) {
    glp_ios_terminate(tree);
    return;
  }
  if (glp_ios_reason(tree) == GLP_IHEUR && glp_ios_curr_node(tree) == 1) {
    glp_ios_heur_sol(tree, state->incumbent->data());
  }
}

// The best k views by branch and bound: x_v (taken) binary, y_g (covered) in [0, 1] with
// y_g <= sum of x_v over the views that see g, sum of x_v <= k; maximise the covered weight.
// Empty when the search did not end with a solution at least as good as `greedy`.
std::vector<std::uint32_t> ExactCover(const Coverage& coverage, std::size_t k,
                                      const std::vector<std::uint32_t>& greedy, double time_limit_s,
                                      const StopCheck& stop) {
  const int views = int(coverage.groups_of_view.size());
  const int groups = int(coverage.group_weight.size());
  glp_prob* problem = glp_create_prob();
  glp_set_obj_dir(problem, GLP_MAX);
  glp_add_cols(problem, views + groups);
  for (int v = 1; v <= views; ++v) glp_set_col_kind(problem, v, GLP_BV);
  for (int g = 1; g <= groups; ++g) {
    glp_set_col_bnds(problem, views + g, GLP_DB, 0.0, 1.0);
    glp_set_obj_coef(problem, views + g, coverage.group_weight[std::size_t(g - 1)]);
  }
  glp_add_rows(problem, groups + 1);
  std::vector<int> rows(1), columns(1);
  std::vector<double> values(1);
  for (int g = 1; g <= groups; ++g) {
    glp_set_row_bnds(problem, g, GLP_UP, 0.0, 0.0);
    rows.push_back(g), columns.push_back(views + g), values.push_back(1.0);
    for (std::uint32_t v : coverage.views_of_group[std::size_t(g - 1)]) {
      rows.push_back(g), columns.push_back(int(v) + 1), values.push_back(-1.0);
    }
  }
  glp_set_row_bnds(problem, groups + 1, GLP_UP, 0.0, double(k));
  for (int v = 1; v <= views; ++v) {
    rows.push_back(groups + 1), columns.push_back(v), values.push_back(1.0);
  }
  glp_load_matrix(problem, int(rows.size()) - 1, rows.data(), columns.data(), values.data());
  // The greedy solution as the first incumbent.
  std::vector<double> incumbent(std::size_t(views + groups) + 1, 0.0);
  for (std::uint32_t v : greedy) {
    incumbent[v + 1] = 1.0;
    for (std::uint32_t g : coverage.groups_of_view[v]) incumbent[std::size_t(views) + g + 1] = 1.0;
  }
  SearchState state{&stop, &incumbent};
  glp_iocp parameters;
  glp_init_iocp(&parameters);
  parameters.presolve = GLP_ON;
  parameters.msg_lev = GLP_MSG_OFF;
  parameters.tm_lim = int(time_limit_s * 1000);
  parameters.cb_func = OnSearchEvent;
  parameters.cb_info = &state;
  // A time limit or a stop ends the search early with its best solution so far, if any.
  glp_intopt(problem, &parameters);
  std::vector<std::uint32_t> chosen;
  const int status = glp_mip_status(problem);
  if (status == GLP_OPT || status == GLP_FEAS) {
    for (int v = 1; v <= views; ++v) {
      if (glp_mip_col_val(problem, v) > 0.5) chosen.push_back(std::uint32_t(v - 1));
    }
  }
  glp_delete_prob(problem);
  if (CoverValue(coverage, chosen) < CoverValue(coverage, greedy)) chosen.clear();
  return chosen;
}

}  // namespace

Status SelectSetCover(const WorkspaceGrid& grid, const VisibilityEngine& engine,
                      const PlanRequest& request, const StopCheck& stop, PlanScratch& scratch,
                      std::vector<ScoredView>* scored) {
  const bool first_per_ray = request.metric == "vuv";
  if (!first_per_ray && request.metric != "fig") {
    throw std::logic_error("set cover asked for with a metric other than fig or vuv");
  }
  // The candidates with a gain, the best kMaxSetCoverCandidates of them by their score alone.
  std::vector<ScoredView> views;
  for (ScoredView& view : *scored) {
    if (view.score > 0 && views.size() < kMaxSetCoverCandidates) views.push_back(std::move(view));
  }
  const std::size_t k = std::size_t(request.top_k);
  if (views.empty()) {
    scored->resize(std::min<std::size_t>(scored->size(), 1));
    return Status::Ok();
  }
  StatusOr<Coverage> coverage = BuildCoverage(grid, engine, first_per_ray, views, stop, scratch);
  if (!coverage.ok()) return coverage.status();
  std::vector<std::uint32_t> all(views.size());
  std::iota(all.begin(), all.end(), 0u);
  const std::vector<std::uint32_t> greedy = ViewsOf(GreedyOrder(*coverage, all, k));
  std::vector<std::uint32_t> chosen = greedy;
  if (greedy.size() == k && views.size() > k) {
    std::vector<std::uint32_t> exact =
        ExactCover(*coverage, k, greedy, kSetCoverTimeLimitSeconds, stop);
    if (!exact.empty()) chosen = std::move(exact);
  }
  VANTAGE_RETURN_IF_ERROR(PollStop(stop));
  // The chosen views, each with its marginal gain given those before it, largest first; a view
  // that adds nothing to the others is left out.
  std::vector<ScoredView> result;
  for (const Pick& pick : GreedyOrder(*coverage, chosen, chosen.size())) {
    ScoredView view = std::move(views[pick.view]);
    view.score = pick.gain;
    view.utility = view.score - request.motion_cost_weight * view.motion_cost;
    result.push_back(std::move(view));
  }
  *scored = std::move(result);
  return Status::Ok();
}

}  // namespace vantage::internal
