#include "termes/planner/TrimmedWorkspace.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace termes::planner {

Plan trim_workspace(const Plan& plan) {
  const Grid& g = plan.workspace;
  if (plan.parent.size() != static_cast<size_t>(g.cells()))
    throw std::invalid_argument("trim_workspace: the plan's parent array is not its workspace's");
  int32_t r0 = plan.row_offset, c0 = plan.col_offset;
  int32_t r1 = r0 + static_cast<int32_t>(plan.input.rows()) - 1;
  int32_t c1 = c0 + static_cast<int32_t>(plan.input.cols()) - 1;
  auto keep = [&](int32_t cell) {
    r0 = std::min(r0, g.row(cell));
    r1 = std::max(r1, g.row(cell));
    c0 = std::min(c0, g.col(cell));
    c1 = std::max(c1, g.col(cell));
  };
  if (plan.initial)
    for (int32_t cell = 0; cell < g.cells(); ++cell)
      if (plan.initial->data()[cell] != 0) keep(cell);
  for (const Action& a : plan.actions) {
    keep(a.cell);
    if (a.carry)  // the robot never leaves the grid between the two actions
      for (int32_t cell : plan.route(a)) keep(cell);
  }
  if (r1 < r0 || c1 < c0) return plan;  // an empty input with nothing to build
  r0 = std::max(r0 - 1, 0);
  c0 = std::max(c0 - 1, 0);
  r1 = std::min(r1 + 1, g.rows - 1);
  c1 = std::min(c1 + 1, g.cols - 1);

  const Grid t{r1 - r0 + 1, c1 - c0 + 1};
  auto inside = [&](int32_t cell) {
    const int32_t r = g.row(cell), c = g.col(cell);
    return r >= r0 && r <= r1 && c >= c0 && c <= c1;
  };
  auto map = [&](int32_t cell) { return t.index(g.row(cell) - r0, g.col(cell) - c0); };

  Plan out;
  out.tree = plan.tree;
  out.input = plan.input;
  out.workspace = t;
  out.row_offset = plan.row_offset - r0;
  out.col_offset = plan.col_offset - c0;
  out.lower_bound = plan.lower_bound;
  if (plan.initial) out.initial = plan.initial->block(r0, c0, t.rows, t.cols);
  out.parent.assign(static_cast<size_t>(t.cells()), kReservoir);
  for (int32_t cell = 0; cell < g.cells(); ++cell) {
    const int32_t p = plan.parent[static_cast<size_t>(cell)];
    // A kept cell with a cut-off parent is on the new boundary: its 4-neighbours
    // inside the old workspace but outside the box are only across the edge.
    if (inside(cell) && p != kReservoir && inside(p))
      out.parent[static_cast<size_t>(map(cell))] = map(p);
  }
  out.actions.reserve(plan.actions.size());
  std::vector<int32_t> route;
  for (const Action& a : plan.actions) {
    if (!a.has_route()) {
      Action b = a;
      b.cell = map(a.cell);
      out.actions.push_back(b);
      continue;
    }
    const auto old = plan.route(a);
    // Enter where the walk last steps in from the cut-off ground.
    auto first = old.begin();
    for (auto it = old.begin(); it != old.end(); ++it)
      if (!inside(*it)) first = it + 1;
    route.clear();
    for (auto it = first; it != old.end(); ++it) route.push_back(map(*it));
    out.add_routed(a.op, map(a.cell), route);
    out.actions.back().carry = a.carry;
  }
  return out;
}

}  // namespace termes::planner
