#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "termes/core/Plan.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/sim/Simulator.hpp"

namespace termes::sim {

/// One tree strategy's plan, executed by the team.
struct TreeTrial {
  std::string tree;
  int64_t operations = 0;
  int64_t makespan = 0;
  int64_t lower_bound = 0;  ///< LB_K of this plan for the team (SimResult::lower_bound)
};

/// `--objective makespan`: the outer loop picks the tree for the team
/// rather than for the block count. rmst trees often hang the whole
/// structure off one trunk that every trip queues on; other trees (more
/// trunks, shorter trips) may cost blocks and still finish sooner. Plans
/// with every strategy but tbt, and tree search with three seeds (from
/// base.search.seed on), simulates each with
/// `sim.robots`, and returns the plan with the shortest makespan (fewer
/// operations on ties). Every trial is recorded in `trials` if given.
Plan plan_for_makespan(const HeightMap& input, const planner::PlannerOptions& base,
                       const SimOptions& sim, std::vector<TreeTrial>* trials = nullptr);

}  // namespace termes::sim
