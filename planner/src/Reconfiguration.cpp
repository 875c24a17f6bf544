#include "termes/planner/Reconfiguration.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "termes/core/InputError.hpp"
#include "termes/planner/BlockReuse.hpp"
#include "termes/planner/MarkerLists.hpp"
#include "termes/planner/TowerByTower.hpp"
#include "termes/planner/TrimmedWorkspace.hpp"

namespace termes::planner {

namespace {

// A plan for `target` on the shared workspace `frame`.
// On `tree` if given, else on the options' tree.
Plan plan_in_frame(const Workspace& frame, const HeightMap& target, const PlannerOptions& options,
                   const std::vector<int32_t>* tree) {
  Workspace ws = frame;
  ws.input = target;
  ws.target = embed(target, ws.grid.rows, ws.grid.cols, ws.row_offset, ws.col_offset);
  Plan plan;
  if (tree) {
    plan = plan_on_tree(ws, *tree, "resumed", options.inner);
  } else if (options.tree == TreeKind::Tbt) {
    plan = tower_by_tower(ws);
  } else if (options.tree == TreeKind::Search) {
    plan = plan_on_tree(ws, search_tree(ws, options.search, options.inner).parent, "search",
                        options.inner);
  } else {
    plan = plan_on_tree(ws, build_tree(ws, options.tree), std::string(tree_name(options.tree)),
                        options.inner);
  }
  plan.workspace = ws.grid;
  return plan;
}

}  // namespace

namespace {

// Takes `initial` down with the reversed plan of it, then builds `goal`, both
// workspace-sized maps on the grid of `frame` (offsets 0).
Plan reconfigure_in(const Workspace& frame, const HeightMap& initial, const HeightMap& goal,
                    const PlannerOptions& options, const std::vector<int32_t>* tree = nullptr) {
  const Plan down = plan_in_frame(frame, initial, options, tree);
  Plan plan = plan_in_frame(frame, goal, options, tree);
  std::vector<Action> up = std::move(plan.actions);
  std::vector<int32_t> up_routes = std::move(plan.route_cells);
  plan.actions.clear();
  plan.route_cells.clear();
  for (auto it = down.actions.rbegin(); it != down.actions.rend(); ++it)
    plan.add_routed(it->op == Op::Add ? Op::Remove : Op::Add, it->cell, action_route(down, *it));
  const auto shift = static_cast<int32_t>(plan.route_cells.size());
  for (Action a : up) {
    if (a.has_route()) a.route_offset += shift;
    plan.actions.push_back(a);
  }
  plan.route_cells.insert(plan.route_cells.end(), up_routes.begin(), up_routes.end());
  plan.tree += "-reconfig";
  plan.initial = initial;
  plan.lower_bound = (goal - initial).cwiseAbs().cast<int64_t>().sum();
  return plan;
}

}  // namespace

Plan plan_reconfiguration(const HeightMap& initial, const HeightMap& goal,
                          const PlannerOptions& options) {
  if (initial.rows() != goal.rows() || initial.cols() != goal.cols())
    throw InputError(
        "--from",
        fmt::format("the initial structure is {}x{} but the goal is {}x{}; they must match",
                    initial.rows(), initial.cols(), goal.rows(), goal.cols()));
  const Workspace padded = compute_workspace(initial.cwiseMax(goal));
  Workspace frame = padded;
  frame.row_offset = frame.col_offset = 0;
  auto in_frame = [&](const HeightMap& m) {
    return embed(m, padded.grid.rows, padded.grid.cols, padded.row_offset, padded.col_offset);
  };
  Plan plan = reconfigure_in(frame, in_frame(initial), in_frame(goal), options);
  plan.input = goal;
  plan.row_offset = padded.row_offset;
  plan.col_offset = padded.col_offset;
  cancel_inverse_pairs(plan);  // where the two structures agree, the junction cancels out
  return options.trim ? trim_workspace(plan) : plan;
}

Plan plan_resumption(const Plan& original, const HeightMap& current,
                     const PlannerOptions& options) {
  const Grid& g = original.workspace;
  if (current.rows() != g.rows || current.cols() != g.cols)
    throw InputError("world state", fmt::format("the heights are {}x{} but the workspace is {}x{}",
                                                current.rows(), current.cols(), g.rows, g.cols));
  Workspace frame;
  frame.grid = g;
  const HeightMap goal = original.target();
  // A tower needs room for its ramp inside the workspace: Algorithm 1's
  // padding, height at most one more than its distance to the boundary,
  // guarantees it for every tree, and every state of a tree plan on such a
  // workspace has it, since markers decay by one per step towards S (Lemma 1).
  // A trimmed workspace (trim_workspace) has less. Then the original plan's
  // own tree, which built the ramps that stand now, is the next best bet,
  // and trees whose paths to S wind differently after it. The marker lists
  // tell whether one fits, by refusing a non-zero marker at S.
  Plan plan;
  bool planned = false;
  auto attempt = [&](const PlannerOptions& o, const std::vector<int32_t>* tree) {
    try {
      plan = reconfigure_in(frame, current, goal, o, tree);
      planned = true;
    } catch (const NoRoomForRamps&) {
    }
  };
  const bool own_tree = original.tree != tree_name(TreeKind::Tbt) &&
                        original.parent.size() == static_cast<size_t>(g.cells());
  attempt(options, nullptr);
  if (!planned && own_tree) attempt(options, &original.parent);
  for (TreeKind k : {TreeKind::Rbr, TreeKind::Cbc, TreeKind::RbrLast, TreeKind::CbcLast,
                     TreeKind::Mst, TreeKind::Rmst}) {
    if (planned) break;
    if (k == options.tree) continue;  // tried first, above
    PlannerOptions o = options;
    o.tree = k;
    attempt(o, nullptr);
  }
  if (!planned) {
    for (int32_t c = 0; c < g.cells(); ++c) {
      const int32_t bd =
          std::min({g.row(c), g.col(c), g.rows - 1 - g.row(c), g.cols - 1 - g.col(c)});
      if (current.data()[c] > bd + 1)
        throw InputError("world state",
                         fmt::format("cell ({}, {}) is {} high, too close to the edge for a ramp",
                                     g.row(c), g.col(c), current.data()[c]));
    }
    throw InputError("world state", "no tree leaves room for the ramps this state needs");
  }
  plan.input = original.input;
  plan.row_offset = original.row_offset;
  plan.col_offset = original.col_offset;
  cancel_inverse_pairs(plan);
  return plan;
}

}  // namespace termes::planner
