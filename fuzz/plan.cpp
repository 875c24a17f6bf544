// Fuzz target: the termes-plan/1 reader (core PlanFile), and the plan
// checker behind it, since whatever the reader accepts is the checker's to
// judge. A plan that parses must be within core/Limits.hpp, name only
// workspace cells, and survive format_plan unchanged; a plan the checker
// passes must add and remove exactly the blocks between its start and its
// target, and stay legal on a trimmed workspace (planner::trim_workspace).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "FuzzCheck.hpp"
#include "termes/core/InputError.hpp"
#include "termes/core/Limits.hpp"
#include "termes/core/PlanFile.hpp"
#include "termes/planner/TrimmedWorkspace.hpp"
#include "termes/sim/PlanChecker.hpp"

namespace {

using namespace termes;

bool same_actions(const Plan& a, const Plan& b) {
  if (a.actions.size() != b.actions.size()) return false;
  for (size_t i = 0; i < a.actions.size(); ++i) {
    const Action &x = a.actions[i], &y = b.actions[i];
    if (x.op != y.op || x.cell != y.cell || x.carry != y.carry || x.has_route() != y.has_route())
      return false;
    if (x.has_route()) {
      const auto rx = a.route(x), ry = b.route(y);
      if (!std::equal(rx.begin(), rx.end(), ry.begin(), ry.end())) return false;
    }
  }
  return true;
}

void check_invariants(const Plan& p) {
  const Grid& g = p.workspace;
  FUZZ_CHECK(g.rows >= 1 && g.cols >= 1, "a workspace has cells");
  FUZZ_CHECK(int64_t{g.rows} * g.cols <= limits::kMaxWorkspaceCells, "kMaxWorkspaceCells");
  FUZZ_CHECK(p.input.rows() >= 1 && p.input.rows() <= limits::kMaxInputSide &&
                 p.input.cols() >= 1 && p.input.cols() <= limits::kMaxInputSide,
             "input sides within kMaxInputSide");
  FUZZ_CHECK(p.input.minCoeff() >= 0 && p.input.maxCoeff() <= limits::kMaxHeight,
             "input heights within [0, kMaxHeight]");
  FUZZ_CHECK(p.row_offset >= 0 && p.col_offset >= 0 && p.row_offset + p.input.rows() <= g.rows &&
                 p.col_offset + p.input.cols() <= g.cols,
             "the input fits in the workspace");
  FUZZ_CHECK(static_cast<int64_t>(p.parent.size()) == g.cells(), "one parent per cell");
  for (int32_t q : p.parent) FUZZ_CHECK(q >= kReservoir && q < g.cells(), "parent in range");
  if (p.initial) {
    FUZZ_CHECK(p.initial->rows() == g.rows && p.initial->cols() == g.cols, "initial is L x W");
    FUZZ_CHECK(p.initial->minCoeff() >= 0 && p.initial->maxCoeff() <= limits::kMaxHeight,
               "initial heights within [0, kMaxHeight]");
  }
  FUZZ_CHECK(p.operations() <= limits::kMaxPlanActions, "kMaxPlanActions");
  for (const Action& a : p.actions) {
    FUZZ_CHECK(a.cell >= 0 && a.cell < g.cells(), "action cell inside the workspace");
    if (!a.has_route()) continue;
    FUZZ_CHECK(a.route_length >= 0 && a.route_length <= limits::kMaxRouteLength, "route length");
    FUZZ_CHECK(
        int64_t{a.route_offset} + a.route_length <= static_cast<int64_t>(p.route_cells.size()),
        "route inside the route pool");
    for (int32_t c : p.route(a)) FUZZ_CHECK(c >= 0 && c < g.cells(), "route cell in workspace");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Plan plan;
  try {
    plan = parse_plan(text, "fuzz");
  } catch (const InputError& e) {
    FUZZ_CHECK(std::string_view(e.what()).starts_with("fuzz"), "errors name their source");
    return 0;
  }
  check_invariants(plan);

  const Plan back = parse_plan(format_plan(plan), "fuzz-roundtrip");
  FUZZ_CHECK(back.tree == plan.tree && back.input == plan.input &&
                 back.workspace.rows == plan.workspace.rows &&
                 back.workspace.cols == plan.workspace.cols && back.row_offset == plan.row_offset &&
                 back.col_offset == plan.col_offset && back.parent == plan.parent &&
                 back.initial == plan.initial && back.lower_bound == plan.lower_bound &&
                 same_actions(back, plan),
             "format_plan then parse_plan is the identity");

  const auto verdict = sim::check_plan(plan);
  if (verdict.ok()) {
    // Independent of the checker's replay: a legal plan's adds minus its
    // removes, cell by cell, are the target minus the start.
    const HeightMap start = plan.start();
    std::vector<int64_t> net(static_cast<size_t>(plan.workspace.cells()), 0);
    for (const Action& a : plan.actions)
      net[static_cast<size_t>(a.cell)] += a.op == Op::Add ? 1 : -1;
    const HeightMap target = plan.target();
    for (int32_t c = 0; c < plan.workspace.cells(); ++c)
      FUZZ_CHECK(start.data()[c] + net[static_cast<size_t>(c)] == target.data()[c],
                 "a legal plan builds its target");
    // The same actions on the smallest workspace that holds them stay legal.
    const Plan trimmed = planner::trim_workspace(plan);
    FUZZ_CHECK(trimmed.actions.size() == plan.actions.size() &&
                   trimmed.workspace.cells() <= plan.workspace.cells(),
               "trimming keeps the actions and never grows the workspace");
    FUZZ_CHECK(sim::check_plan(trimmed).ok(), "trimming a legal plan keeps it legal");
  }
  return 0;
}
