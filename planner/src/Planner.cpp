#include "termes/planner/Planner.hpp"

#include <stdexcept>

#include "termes/planner/LowerBounds.hpp"
#include "termes/planner/MarkerLists.hpp"
#include "termes/planner/PlanGeneration.hpp"
#include "termes/planner/RootedTree.hpp"
#include "termes/planner/SpanningTrees.hpp"
#include "termes/planner/TowerByTower.hpp"
#include "termes/planner/TrimmedWorkspace.hpp"

namespace termes::planner {

std::vector<int32_t> build_tree(const Workspace& ws, TreeKind kind) {
  switch (kind) {
    case TreeKind::Rbr: return row_by_row_tree(ws.grid, false);
    case TreeKind::RbrLast: return row_by_row_tree(ws.grid, true);
    case TreeKind::Cbc: return column_by_column_tree(ws.grid, false);
    case TreeKind::CbcLast: return column_by_column_tree(ws.grid, true);
    case TreeKind::Mst: return minimum_spanning_tree(ws);
    case TreeKind::Rmst: return reweighted_mst(ws);
    case TreeKind::Tbt:
    case TreeKind::Search: break;
  }
  throw std::invalid_argument("build_tree: tbt and search are not fixed trees");
}

Plan plan_on_tree(const Workspace& ws, std::vector<int32_t> parent, std::string tree_name,
                  const InnerLoopOptions& inner) {
  const RootedTree tree(std::move(parent));
  const MarkerLists lists = build_marker_lists(tree, ws.target, inner);
  Plan plan;
  plan.tree = std::move(tree_name);
  plan.actions.reserve(static_cast<size_t>(lists.total_variation()));
  generate_actions(tree, lists, plan.actions);
  plan.parent = tree.parent();
  return plan;
}

Plan make_plan(const HeightMap& input, const PlannerOptions& options, PlanReport* report) {
  const Workspace ws = compute_workspace(input);
  Plan plan;
  if (options.tree == TreeKind::Tbt) {
    plan = tower_by_tower(ws);
  } else if (options.tree == TreeKind::Search) {
    SearchResult found = search_tree(ws, options.search, options.inner);
    plan = plan_on_tree(ws, found.parent, "search", options.inner);
    // The search scores trees without the paper fallback; make sure the
    // result is never worse than the seed the user would otherwise get.
    Plan seed = plan_on_tree(ws, build_tree(ws, TreeKind::Rmst), "search", options.inner);
    if (seed.operations() < plan.operations()) plan = std::move(seed);
    if (report) report->search = std::move(found);
  } else {
    plan = plan_on_tree(ws, build_tree(ws, options.tree), std::string(tree_name(options.tree)),
                        options.inner);
  }
  plan.input = ws.input;
  plan.workspace = ws.grid;
  plan.row_offset = ws.row_offset;
  plan.col_offset = ws.col_offset;
  plan.lower_bound = lower_bounds(input).best();
  return options.trim ? trim_workspace(plan) : plan;
}

}  // namespace termes::planner
