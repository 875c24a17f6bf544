#include "termes/planner/TowerByTower.hpp"

#include <fmt/format.h>

#include "termes/core/InputError.hpp"
#include "termes/planner/MarkerLists.hpp"
#include "termes/planner/PlanGeneration.hpp"
#include "termes/planner/SpanningTrees.hpp"

namespace termes::planner {

namespace {
// Explicit routes make tbt plans grow as h^2 * distance; refuse silly sizes.
constexpr int64_t kMaxRouteCells = int64_t{1} << 28;
}  // namespace

Plan tower_by_tower(const Workspace& ws) {
  const Grid& g = ws.grid;
  Plan plan;
  plan.tree = "tbt";
  plan.parent = column_by_column_tree(g, false);

  int64_t route_cells = 0;
  for (int32_t cell = 0; cell < g.cells(); ++cell) {
    const int64_t h = ws.height(cell);
    route_cells += h * h * (g.row(cell) + h);
  }
  if (route_cells > kMaxRouteCells)
    throw InputError("structure",
                     fmt::format("tbt would write {} route cells, above its limit of {}; "
                                 "use another tree",
                                 route_cells, kMaxRouteCells));

  std::vector<int32_t> chain, mini_parent;
  std::vector<Action> mini_actions;
  for (int32_t i = ws.row_offset + static_cast<int32_t>(ws.input.rows()) - 1; i >= ws.row_offset;
       --i) {
    for (int32_t j = ws.col_offset + static_cast<int32_t>(ws.input.cols()) - 1; j >= ws.col_offset;
         --j) {
      const int32_t h = ws.height(g.index(i, j));
      if (h == 0) continue;
      chain.clear();
      const int32_t foot = h == 1 ? j : j - (h - 1);  // inside: the workspace pads by h-1
      const int32_t last_column_row = h == 1 ? i - 1 : i;
      for (int32_t r = 0; r <= last_column_row; ++r) chain.push_back(g.index(r, foot));
      for (int32_t c = foot + 1; c <= j; ++c) chain.push_back(g.index(i, c));
      if (h == 1) chain.push_back(g.index(i, j));

      const auto m = static_cast<int32_t>(chain.size());
      mini_parent.resize(static_cast<size_t>(m));
      for (int32_t p = 0; p < m; ++p) mini_parent[p] = p - 1;  // p = 0 hangs off S
      HeightMap mini = HeightMap::Zero(1, m);
      mini(0, m - 1) = h;
      const RootedTree tree(mini_parent);
      mini_actions.clear();
      generate_actions(tree, build_marker_lists(tree, mini, {InnerLoop::Paper}), mini_actions);
      for (const Action& a : mini_actions)
        plan.add_routed(a.op, chain[a.cell],
                        std::span<const int32_t>(chain.data(), static_cast<size_t>(a.cell)));
    }
  }
  return plan;
}

}  // namespace termes::planner
