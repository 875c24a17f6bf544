#include "termes/sim/MakespanObjective.hpp"

#include <limits>

#include "termes/planner/TreeKind.hpp"
#include "termes/sim/CheckedPlan.hpp"

namespace termes::sim {

Plan plan_for_makespan(const HeightMap& input, const planner::PlannerOptions& base,
                       const SimOptions& sim, std::vector<TreeTrial>* trials) {
  // Not tbt: it rebuilds a ramp per tower, and measured on every Table 2
  // model it is the slowest team as well as the most blocks.
  std::vector<planner::TreeKind> kinds;
  for (planner::TreeKind k : planner::all_tree_kinds())
    if (k != planner::TreeKind::Tbt) kinds.push_back(k);
  kinds.push_back(planner::TreeKind::Search);
  Plan best;
  int64_t best_makespan = std::numeric_limits<int64_t>::max();
  // Tree search with three seeds: searched trees of the same block count
  // differ a lot for a team (on the Eiffel Tower with 8 robots, one seed in
  // four gives a tree 14 % slower than the rest).
  constexpr int kSearchSeeds = 3;
  for (int i = 0; i < kSearchSeeds - 1; ++i) kinds.push_back(planner::TreeKind::Search);
  uint64_t seed = base.search.seed;
  for (planner::TreeKind kind : kinds) {
    planner::PlannerOptions options = base;
    options.tree = kind;
    if (kind == planner::TreeKind::Search) options.search.seed = seed++;
    Plan plan = make_checked_plan(input, options);
    const SimResult result = simulate(plan, sim);
    const int64_t makespan = result.schedule.makespan;
    if (trials) trials->push_back({plan.tree, plan.operations(), makespan, result.lower_bound});
    if (makespan < best_makespan ||
        (makespan == best_makespan && plan.operations() < best.operations())) {
      best_makespan = makespan;
      best = std::move(plan);
    }
  }
  return best;
}

}  // namespace termes::sim
