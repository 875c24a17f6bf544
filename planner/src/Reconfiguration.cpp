#include "termes/planner/Reconfiguration.hpp"

#include <fmt/format.h>

#include "termes/core/InputError.hpp"
#include "termes/planner/BlockReuse.hpp"
#include "termes/planner/TowerByTower.hpp"

namespace termes::planner {

namespace {

// A plan for `target` on the shared workspace `frame`.
Plan plan_in_frame(const Workspace& frame, const HeightMap& target, const PlannerOptions& options) {
  Workspace ws = frame;
  ws.input = target;
  ws.target = embed(target, ws.grid.rows, ws.grid.cols, ws.row_offset, ws.col_offset);
  Plan plan;
  if (options.tree == TreeKind::Tbt) {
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

Plan plan_reconfiguration(const HeightMap& initial, const HeightMap& goal,
                          const PlannerOptions& options) {
  if (initial.rows() != goal.rows() || initial.cols() != goal.cols())
    throw InputError(
        "--from",
        fmt::format("the initial structure is {}x{} but the goal is {}x{}; they must match",
                    initial.rows(), initial.cols(), goal.rows(), goal.cols()));
  const Workspace frame = compute_workspace(initial.cwiseMax(goal));
  const Plan down = plan_in_frame(frame, initial, options);
  Plan plan = plan_in_frame(frame, goal, options);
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
  plan.input = goal;
  plan.row_offset = frame.row_offset;
  plan.col_offset = frame.col_offset;
  plan.initial =
      embed(initial, frame.grid.rows, frame.grid.cols, frame.row_offset, frame.col_offset);
  plan.lower_bound = (goal - initial).cwiseAbs().cast<int64_t>().sum();
  cancel_inverse_pairs(plan);  // where the two structures agree, the junction cancels out
  return plan;
}

}  // namespace termes::planner
