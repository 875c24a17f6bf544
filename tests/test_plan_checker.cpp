// The independent plan checker. Style: one valid plan, then one broken plan
// per rule, each asserting the specific rule and the index of the offending
// action (-1 for the parent array, operations() for the final state).
#include <algorithm>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/Matrices.hpp"
#include "termes/core/RandomStructure.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/TreeKind.hpp"
#include "termes/sim/PlanChecker.hpp"
#include "termes/sim/WorldRules.hpp"

namespace {

using termes::Action;
using termes::Grid;
using termes::HeightMap;
using termes::kReservoir;
using termes::Op;
using termes::Plan;
using termes::planner::TreeKind;
using termes::sim::check_plan;
using termes::sim::PlanCheckOptions;
using termes::sim::PlanCheckResult;
using termes::sim::PlanRule;
using ::testing::HasSubstr;
using ::testing::StartsWith;

using Reach = PlanCheckOptions::Reachability;

using termes::test::matrix;

/// A 3x3 pyramid; every planner pads it into a 5x5 workspace at offset (1, 1).
HeightMap pyramid() { return matrix(3, 3, {1, 2, 1, 2, 3, 2, 1, 2, 1}); }

Plan make(TreeKind kind, const HeightMap& s = pyramid()) {
  return termes::planner::make_plan(s, {.tree = kind});
}

PlanCheckResult check(const Plan& plan, Reach reach = Reach::Never) {
  PlanCheckOptions options;
  options.reachability = reach;
  return check_plan(plan, options);
}

/// Asserts that `plan` breaks exactly `rule` first, at `action`; checks the
/// verdict is the same with and without the BFS reachability check.
void expect_violation(const Plan& plan, PlanRule rule, int64_t action) {
  for (Reach reach : {Reach::Never, Reach::Always}) {
    const PlanCheckResult r = check(plan, reach);
    ASSERT_FALSE(r.ok()) << "expected " << termes::sim::rule_name(rule) << " at action " << action;
    EXPECT_EQ(r.violation->rule, rule) << r.message();
    EXPECT_EQ(r.violation->action, action) << r.message();
    EXPECT_FALSE(r.violation->detail.empty());
    EXPECT_THAT(r.message(), HasSubstr(std::string(termes::sim::rule_name(rule))));
  }
}

void expect_ok(const Plan& plan) {
  for (Reach reach : {Reach::Never, Reach::Always, Reach::Auto}) {
    const PlanCheckResult r = check(plan, reach);
    EXPECT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r.message(), "ok");
  }
}

/// Gives action `i` a new explicit route (appended to the route pool).
void set_route(Plan& plan, size_t i, const std::vector<int32_t>& route) {
  Action& a = plan.actions[i];
  a.route_offset = static_cast<int32_t>(plan.route_cells.size());
  a.route_length = static_cast<int32_t>(route.size());
  plan.route_cells.insert(plan.route_cells.end(), route.begin(), route.end());
}

std::vector<int32_t> route_of(const Plan& plan, size_t i) {
  const auto r = plan.route(plan.actions[i]);
  return {r.begin(), r.end()};
}

/// An empty 4x4 world for hand-built plans: input = workspace, no offsets;
/// boundary cells hang off S, interior cells off the cell above them.
Plan hand_plan() {
  Plan p;
  p.tree = "hand";
  p.workspace = Grid{4, 4};
  p.input = HeightMap::Zero(4, 4);
  p.parent.resize(16);
  for (int32_t c = 0; c < 16; ++c)
    p.parent[static_cast<size_t>(c)] = p.workspace.is_boundary(c) ? kReservoir : c - 4;
  return p;
}

int32_t at(int32_t r, int32_t c) { return Grid{4, 4}.index(r, c); }

Action implicit(Op op, int32_t cell) {
  Action a;
  a.op = op;
  a.cell = cell;
  return a;
}

// ---------------------------------------------------------------------------
// Valid plans.

TEST(PlanChecker, EveryTreeKindMakesLegalPlans) {
  for (const HeightMap& s : {pyramid(), matrix(3, 3, {3, 3, 3, 3, 3, 3, 3, 3, 3}),
                             termes::random_structure(4, 5, 4, 0.3, 11)}) {
    for (TreeKind kind : termes::planner::all_tree_kinds()) {
      SCOPED_TRACE(std::string(termes::planner::tree_name(kind)));
      expect_ok(make(kind, s));
    }
  }
}

TEST(PlanChecker, TbtPlansUseExplicitRoutes) {
  const Plan plan = make(TreeKind::Tbt);
  ASSERT_FALSE(plan.actions.empty());
  for (const Action& a : plan.actions) ASSERT_TRUE(a.has_route());
  expect_ok(plan);
}

TEST(PlanChecker, HandBuiltLegalPlan) {
  Plan p = hand_plan();
  p.input(0, 1) = 1;
  p.input(1, 1) = 1;
  // (1, 1) is interior; its tree route is S -> (0, 1), level with it while (0, 1) is empty.
  p.actions.push_back(implicit(Op::Add, at(1, 1)));
  p.actions.push_back(implicit(Op::Add, at(0, 1)));  // from outside, onto a boundary cell
  expect_ok(p);
}

// ---------------------------------------------------------------------------
// Broken actions.

TEST(PlanChecker, DroppedFirstActionIsCaughtOnlyAtTheEnd) {
  Plan plan = make(TreeKind::Rbr);
  expect_ok(plan);
  ASSERT_EQ(plan.workspace.row(plan.actions[0].cell), 1);
  ASSERT_EQ(plan.workspace.col(plan.actions[0].cell), 3);
  plan.actions.erase(plan.actions.begin());
  // rbr's first block goes on (1, 3), the top-right corner of the pyramid, a
  // leaf of the row-by-row tree that no later action builds on or walks over.
  // Without it every remaining action is still legal, so only the final
  // comparison notices: (1, 3) ends at 0 instead of 1.
  expect_violation(plan, PlanRule::FinalHeightMismatch, plan.operations());
  EXPECT_THAT(check(plan).message(), HasSubstr("(1, 3) ends at height 0"));
}

TEST(PlanChecker, DroppedActionUnderARobotIsAHeightMismatch) {
  Plan plan = make(TreeKind::Rbr);
  ASSERT_GE(plan.actions.size(), 3u);
  // rbr starts +(1,3) +(1,2) +(1,1) +(1,2): with +(1,2) (action 1) gone, the
  // robot adds (1,1) and then stands on it (height 1) to add onto (1,2),
  // which is still at 0: action 2 of the broken plan.
  plan.actions.erase(plan.actions.begin() + 1);
  expect_violation(plan, PlanRule::AddHeightMismatch, 2);
}

TEST(PlanChecker, EverySingleDroppedActionIsIllegal) {
  // Dropping an action changes the total number of blocks, so the plan can
  // never end right; and the prefix before the gap is unchanged, so nothing
  // is reported before the gap.
  for (TreeKind kind : {TreeKind::Rbr, TreeKind::Rmst, TreeKind::Tbt}) {
    const Plan plan = make(kind);
    for (size_t i = 0; i < plan.actions.size(); ++i) {
      Plan broken = plan;
      broken.actions.erase(broken.actions.begin() + static_cast<std::ptrdiff_t>(i));
      const auto r = check(broken);
      ASSERT_FALSE(r.ok()) << termes::planner::tree_name(kind) << " without action " << i;
      EXPECT_GE(r.violation->action, static_cast<int64_t>(i));
    }
  }
}

TEST(PlanChecker, SwappedAdjacentActions) {
  for (TreeKind kind : {TreeKind::Rbr, TreeKind::Rmst}) {
    SCOPED_TRACE(std::string(termes::planner::tree_name(kind)));
    const Plan plan = make(kind);
    std::optional<size_t> found;
    PlanCheckResult result;
    for (size_t i = 0; i + 1 < plan.actions.size() && !found; ++i) {
      Plan swapped = plan;
      std::swap(swapped.actions[i], swapped.actions[i + 1]);
      result = check(swapped);
      if (!result.ok()) found = i;
    }
    ASSERT_TRUE(found) << "no adjacent swap breaks the plan";
    // The prefix is unchanged and, if both swapped actions were legal, the
    // heights after them would be the same as before; so the violation is
    // at one of the two swapped actions.
    EXPECT_TRUE(result.violation->action == static_cast<int64_t>(*found) ||
                result.violation->action == static_cast<int64_t>(*found + 1))
        << result.message();
    // Both planners build by adding; a swap puts an add before the block the
    // robot should stand on (or after the one it stands on), so the robot is
    // no longer level with the target.
    EXPECT_EQ(result.violation->rule, PlanRule::AddHeightMismatch) << result.message();
    if (kind == TreeKind::Rbr) {
      // +(1,3) from (1,2) must come before +(1,2): swapped, the robot stands on
      // the new block at (1,2) and (1,3) is one below it.
      EXPECT_EQ(*found, 0u);
      EXPECT_EQ(result.violation->action, 1);
    }
  }
}

TEST(PlanChecker, RemovalFromTheGround) {
  Plan p = hand_plan();
  p.actions.push_back(implicit(Op::Remove, at(0, 2)));
  expect_violation(p, PlanRule::RemoveFromGround, 0);

  // The same in a planner's plan: a remove of a cell that is empty at that point.
  Plan plan = make(TreeKind::Rbr);
  plan.actions.insert(plan.actions.begin(), implicit(Op::Remove, plan.actions[0].cell));
  expect_violation(plan, PlanRule::RemoveFromGround, 0);
}

TEST(PlanChecker, AddAtWrongHeight) {
  // The robot stands on (0, 1) at height 1; (0, 2) is at 0: adding needs level.
  Plan p = hand_plan();
  p.initial = HeightMap::Zero(4, 4);
  (*p.initial)(0, 1) = 1;
  p.input = *p.initial;
  p.input(0, 2) = 1;
  p.add_routed(Op::Add, at(0, 2), std::vector<int32_t>{at(0, 1)});
  expect_violation(p, PlanRule::AddHeightMismatch, 0);

  // Control: with (0, 2) level with the robot, the same add is legal.
  Plan ok = p;
  (*ok.initial)(0, 2) = 1;
  ok.input(0, 2) = 2;
  expect_ok(ok);
}

TEST(PlanChecker, AddAtWrongHeightOnATreeRoute) {
  // Implicit route to (1, 1) stands on its parent (0, 1), which is at 1.
  Plan p = hand_plan();
  p.initial = HeightMap::Zero(4, 4);
  (*p.initial)(0, 1) = 1;
  p.input = *p.initial;
  p.input(1, 1) = 1;
  p.actions.push_back(implicit(Op::Add, at(1, 1)));
  expect_violation(p, PlanRule::AddHeightMismatch, 0);
}

TEST(PlanChecker, RemoveAtWrongHeight) {
  // (0, 2) holds one block; the robot on (0, 1) is level with it, not one below.
  Plan p = hand_plan();
  p.initial = HeightMap::Zero(4, 4);
  (*p.initial)(0, 1) = 1;
  (*p.initial)(0, 2) = 1;
  p.input = *p.initial;
  p.input(0, 2) = 0;
  p.add_routed(Op::Remove, at(0, 2), std::vector<int32_t>{at(0, 1)});
  expect_violation(p, PlanRule::RemoveHeightMismatch, 0);

  // Control: from the ground next to it, the removal is legal.
  Plan ok = p;
  (*ok.initial)(0, 1) = 0;
  ok.input(0, 1) = 0;
  expect_ok(ok);
}

TEST(PlanChecker, RemoveAtWrongHeightInAPlannerPlan) {
  // Append "- c" for a cell c that, in the finished structure, is level with
  // its tree parent: the robot would take a block off from level, not from
  // one below. (The pyramid has no such cell; a flat slab has plenty.)
  Plan plan = make(TreeKind::Rbr, matrix(2, 3, {1, 1, 1, 1, 1, 1}));
  expect_ok(plan);
  const HeightMap target = plan.target();
  std::optional<int32_t> cell;
  for (int32_t c = 0; c < plan.workspace.cells() && !cell; ++c) {
    const int32_t p = plan.parent[static_cast<size_t>(c)];
    if (p != kReservoir && target.data()[c] >= 1 && target.data()[p] == target.data()[c]) {
      // the tree route to p must itself be walkable at the end of the plan
      bool walkable = true;
      for (int32_t v = p; v != kReservoir; v = plan.parent[static_cast<size_t>(v)]) {
        const int32_t up = plan.parent[static_cast<size_t>(v)];
        walkable = walkable &&
                   (up == kReservoir
                        ? termes::sim::WorldRules::can_enter(target.data()[v])
                        : termes::sim::WorldRules::can_step(target.data()[v], target.data()[up]));
      }
      if (walkable) cell = c;
    }
  }
  ASSERT_TRUE(cell) << "no suitable cell in the rbr slab plan";
  plan.actions.push_back(implicit(Op::Remove, *cell));
  expect_violation(plan, PlanRule::RemoveHeightMismatch, plan.operations() - 1);
}

// ---------------------------------------------------------------------------
// Explicit routes.

TEST(PlanChecker, RouteStepNotAdjacent) {
  Plan p = hand_plan();
  p.input(2, 2) = 1;
  p.add_routed(Op::Add, at(2, 2), std::vector<int32_t>{at(0, 1), at(2, 1)});  // jumps a row
  expect_violation(p, PlanRule::RouteStepNotAdjacent, 0);

  Plan ok = hand_plan();
  ok.input(2, 2) = 1;
  ok.add_routed(Op::Add, at(2, 2), std::vector<int32_t>{at(0, 1), at(1, 1), at(2, 1)});
  expect_ok(ok);
}

TEST(PlanChecker, RouteStepNotAdjacentInATbtPlan) {
  Plan plan = make(TreeKind::Tbt);
  size_t i = 0;
  while (i < plan.actions.size() && plan.actions[i].route_length < 3) ++i;
  ASSERT_LT(i, plan.actions.size()) << "no tbt route of 3+ cells";
  std::vector<int32_t> route = route_of(plan, i);
  route.erase(route.begin() + 1);  // skip the second cell: the first step jumps two cells
  set_route(plan, i, route);
  expect_violation(plan, PlanRule::RouteStepNotAdjacent, static_cast<int64_t>(i));
}

TEST(PlanChecker, RouteStepTooSteep) {
  // Entering at (0, 1) on the ground, then up two blocks onto (1, 1).
  Plan p = hand_plan();
  p.initial = HeightMap::Zero(4, 4);
  (*p.initial)(1, 1) = 2;
  (*p.initial)(1, 2) = 2;
  p.input = *p.initial;
  p.input(1, 2) = 3;
  p.add_routed(Op::Add, at(1, 2), std::vector<int32_t>{at(0, 1), at(1, 1)});
  expect_violation(p, PlanRule::RouteStepTooSteep, 0);

  // Control: a one-block ramp at (0, 1) makes the same route legal.
  Plan ok = p;
  (*ok.initial)(0, 1) = 1;
  ok.input(0, 1) = 1;
  expect_ok(ok);
}

TEST(PlanChecker, RouteStepTooSteepOnATreeRoute) {
  // (2, 1)'s tree route is S -> (0, 1) -> (1, 1); (1, 1) is two above (0, 1).
  Plan p = hand_plan();
  p.initial = HeightMap::Zero(4, 4);
  (*p.initial)(1, 1) = 2;
  (*p.initial)(2, 1) = 2;
  p.input = *p.initial;
  p.input(2, 1) = 3;
  p.actions.push_back(implicit(Op::Add, at(2, 1)));
  expect_violation(p, PlanRule::RouteStepTooSteep, 0);
}

TEST(PlanChecker, RouteStartNotBoundary) {
  Plan p = hand_plan();
  p.input(1, 2) = 1;
  p.add_routed(Op::Add, at(1, 2), std::vector<int32_t>{at(1, 1)});  // (1, 1) is interior
  expect_violation(p, PlanRule::RouteStartNotBoundary, 0);

  Plan ok = hand_plan();
  ok.input(1, 2) = 1;
  ok.add_routed(Op::Add, at(1, 2), std::vector<int32_t>{at(0, 2)});
  expect_ok(ok);
}

TEST(PlanChecker, RouteStartNotBoundaryInATbtPlan) {
  Plan plan = make(TreeKind::Tbt);
  // Find a route whose second cell is interior and start it there.
  std::optional<size_t> found;
  for (size_t i = 0; i < plan.actions.size() && !found; ++i) {
    const auto r = route_of(plan, i);
    if (r.size() >= 2 && !plan.workspace.is_boundary(r[1])) found = i;
  }
  ASSERT_TRUE(found);
  std::vector<int32_t> route = route_of(plan, *found);
  route.erase(route.begin());
  set_route(plan, *found, route);
  expect_violation(plan, PlanRule::RouteStartNotBoundary, static_cast<int64_t>(*found));
}

TEST(PlanChecker, RouteEntryTooHigh) {
  // (0, 1) is two blocks high: a robot cannot step onto it from outside.
  Plan p = hand_plan();
  p.initial = HeightMap::Zero(4, 4);
  (*p.initial)(0, 1) = 2;
  (*p.initial)(0, 2) = 2;
  p.input = *p.initial;
  p.input(0, 2) = 3;
  p.add_routed(Op::Add, at(0, 2), std::vector<int32_t>{at(0, 1)});
  expect_violation(p, PlanRule::RouteEntryTooHigh, 0);

  // Control: at height 1 the robot can step on and add level with itself.
  Plan ok = p;
  (*ok.initial)(0, 1) = 1;
  (*ok.initial)(0, 2) = 1;
  ok.input = *ok.initial;
  ok.input(0, 2) = 2;
  expect_ok(ok);
}

TEST(PlanChecker, RouteEntryTooHighOnATreeRoute) {
  // (1, 1)'s tree route enters at its parent (0, 1), two blocks high.
  Plan p = hand_plan();
  p.initial = HeightMap::Zero(4, 4);
  (*p.initial)(0, 1) = 2;
  (*p.initial)(1, 1) = 2;
  p.input = *p.initial;
  p.input(1, 1) = 3;
  p.actions.push_back(implicit(Op::Add, at(1, 1)));
  expect_violation(p, PlanRule::RouteEntryTooHigh, 0);
}

TEST(PlanChecker, StandNotAdjacent) {
  // The route ends at the corner (0, 0), diagonal to (1, 1): not a 4-neighbour.
  Plan p = hand_plan();
  p.input(1, 1) = 1;
  p.add_routed(Op::Add, at(1, 1), std::vector<int32_t>{at(0, 0)});
  expect_violation(p, PlanRule::StandNotAdjacent, 0);
}

TEST(PlanChecker, StandOutsideNextToAnInteriorCell) {
  // An empty explicit route means "stand outside at S": only boundary cells are next to S.
  Plan p = hand_plan();
  p.input(1, 1) = 1;
  p.add_routed(Op::Add, at(1, 1), std::vector<int32_t>{});
  expect_violation(p, PlanRule::StandNotAdjacent, 0);

  Plan ok = hand_plan();
  ok.input(0, 1) = 1;
  ok.add_routed(Op::Add, at(0, 1), std::vector<int32_t>{});
  expect_ok(ok);
}

TEST(PlanChecker, StandingOnTheTargetIsNotAdjacent) {
  Plan p = hand_plan();
  p.input(0, 1) = 1;
  p.add_routed(Op::Add, at(0, 1), std::vector<int32_t>{at(0, 1)});
  expect_violation(p, PlanRule::StandNotAdjacent, 0);
}

TEST(PlanChecker, RouteEndingAwayFromTheTargetInATbtPlan) {
  Plan plan = make(TreeKind::Tbt);
  size_t i = 0;
  while (i < plan.actions.size() && plan.actions[i].route_length < 2) ++i;
  ASSERT_LT(i, plan.actions.size());
  std::vector<int32_t> route = route_of(plan, i);
  route.pop_back();  // still a walkable prefix, but it stops two cells short
  set_route(plan, i, route);
  expect_violation(plan, PlanRule::StandNotAdjacent, static_cast<int64_t>(i));
}

// ---------------------------------------------------------------------------
// Final state.

TEST(PlanChecker, WrongFinalHeight) {
  Plan plan = make(TreeKind::Rmst);
  plan.input(0, 0) += 1;  // the structure changed after planning
  expect_violation(plan, PlanRule::FinalHeightMismatch, plan.operations());
  const std::string where =
      "(" + std::to_string(plan.row_offset) + ", " + std::to_string(plan.col_offset) + ")";
  EXPECT_THAT(check(plan).message(), StartsWith("action " + std::to_string(plan.operations()) +
                                                ": final-height-mismatch: " + where));
}

TEST(PlanChecker, EmptyPlanForANonEmptyStructure) {
  Plan p = hand_plan();
  p.input(2, 2) = 1;
  expect_violation(p, PlanRule::FinalHeightMismatch, 0);
}

// ---------------------------------------------------------------------------
// The parent array.

TEST(PlanChecker, ParentNotAdjacent) {
  Plan plan = make(TreeKind::Rbr);
  const Grid& g = plan.workspace;
  plan.parent[static_cast<size_t>(g.index(2, 2))] = g.index(2, 4);  // two columns away
  expect_violation(plan, PlanRule::ParentNotAdjacent, -1);
  EXPECT_THAT(check(plan).message(), StartsWith("parent array: parent-not-adjacent: "));
}

TEST(PlanChecker, ParentIsItself) {
  Plan plan = make(TreeKind::Rmst);
  const int32_t c = plan.workspace.index(2, 2);
  plan.parent[static_cast<size_t>(c)] = c;
  expect_violation(plan, PlanRule::ParentNotAdjacent, -1);
}

TEST(PlanChecker, ParentOutsideTheWorkspace) {
  Plan plan = make(TreeKind::Rbr);
  plan.parent[3] = plan.workspace.cells();
  expect_violation(plan, PlanRule::ParentNotAdjacent, -1);
}

TEST(PlanChecker, ParentCycle) {
  Plan plan = make(TreeKind::Rbr);
  const Grid& g = plan.workspace;
  const int32_t a = g.index(2, 2), b = g.index(2, 3);  // adjacent interior cells
  plan.parent[static_cast<size_t>(a)] = b;
  plan.parent[static_cast<size_t>(b)] = a;
  expect_violation(plan, PlanRule::ParentCycle, -1);
  EXPECT_THAT(check(plan).message(), HasSubstr("never reaches S"));
}

TEST(PlanChecker, LongerParentCycle) {
  Plan p = hand_plan();
  // The four interior cells point round in a square.
  p.parent[static_cast<size_t>(at(1, 1))] = at(1, 2);
  p.parent[static_cast<size_t>(at(1, 2))] = at(2, 2);
  p.parent[static_cast<size_t>(at(2, 2))] = at(2, 1);
  p.parent[static_cast<size_t>(at(2, 1))] = at(1, 1);
  expect_violation(p, PlanRule::ParentCycle, -1);
}

TEST(PlanChecker, InteriorCellHangingOffTheReservoir) {
  Plan plan = make(TreeKind::Rmst);
  plan.parent[static_cast<size_t>(plan.workspace.index(2, 2))] = kReservoir;
  expect_violation(plan, PlanRule::ReservoirNotBoundary, -1);
  EXPECT_THAT(check(plan).message(),
              StartsWith("parent array: reservoir-parent-not-boundary: (2, 2)"));
}

// ---------------------------------------------------------------------------
// Start state.

TEST(PlanChecker, ReplaysFromTheInitialState) {
  // A hand plan that only makes sense from its initial state: take the one
  // block on (0, 0) away, from outside.
  Plan p = hand_plan();
  p.initial = HeightMap::Zero(4, 4);
  (*p.initial)(0, 0) = 1;
  p.actions.push_back(implicit(Op::Remove, at(0, 0)));
  expect_ok(p);
  Plan without = p;
  without.initial.reset();
  expect_violation(without, PlanRule::RemoveFromGround, 0);
}

TEST(PlanChecker, SecondHalfOfAPlanFromTheMiddleState) {
  for (TreeKind kind : {TreeKind::Rbr, TreeKind::Rmst, TreeKind::Tbt}) {
    SCOPED_TRACE(std::string(termes::planner::tree_name(kind)));
    const Plan plan = make(kind);
    const size_t half = plan.actions.size() / 2;
    HeightMap middle = plan.start();
    for (size_t i = 0; i < half; ++i)
      middle.data()[plan.actions[i].cell] += plan.actions[i].op == Op::Add ? 1 : -1;
    Plan tail = plan;
    tail.initial = middle;
    tail.actions.erase(tail.actions.begin(),
                       tail.actions.begin() + static_cast<std::ptrdiff_t>(half));
    expect_ok(tail);
    // From all zeros the same tail builds only part of the structure (or breaks sooner).
    Plan from_zero = tail;
    from_zero.initial.reset();
    EXPECT_FALSE(check(from_zero).ok());
  }
}

TEST(PlanChecker, ExplicitAllZeroInitialStateIsTheDefault) {
  Plan plan = make(TreeKind::Rbr);
  plan.initial = HeightMap::Zero(plan.workspace.rows, plan.workspace.cols);
  expect_ok(plan);
}

TEST(PlanChecker, InitialStateThatAlreadyIsTheTarget) {
  Plan plan = make(TreeKind::Rbr);
  plan.initial = plan.target();
  plan.actions.clear();
  expect_ok(plan);
}

// ---------------------------------------------------------------------------
// Reachability options.

TEST(PlanChecker, ReachabilityAlwaysAndNeverAgreeOnLegalPlans) {
  for (TreeKind kind : termes::planner::all_tree_kinds()) {
    SCOPED_TRACE(std::string(termes::planner::tree_name(kind)));
    const Plan plan = make(kind);
    const PlanCheckResult always = check(plan, Reach::Always);
    const PlanCheckResult never = check(plan, Reach::Never);
    EXPECT_TRUE(always.ok()) << always.message();
    EXPECT_TRUE(never.ok()) << never.message();
    EXPECT_TRUE(always.reachability_checked);
    EXPECT_FALSE(never.reachability_checked);
  }
}

TEST(PlanChecker, ReachabilityAutoFollowsItsBudget) {
  const Plan plan = make(TreeKind::Rmst);
  PlanCheckOptions options;  // Auto by default; a 5x5 plan is far under the budget
  EXPECT_TRUE(check_plan(plan, options).reachability_checked);
  options.auto_budget = 0;
  const PlanCheckResult skipped = check_plan(plan, options);
  EXPECT_FALSE(skipped.reachability_checked);
  EXPECT_TRUE(skipped.ok());
  options.auto_budget = static_cast<int64_t>(plan.workspace.cells()) * plan.operations();
  EXPECT_TRUE(check_plan(plan, options).reachability_checked);  // the budget is inclusive
}

TEST(PlanChecker, ReachabilityIsReportedOnIllegalPlansToo) {
  Plan plan = make(TreeKind::Rbr);
  plan.input(0, 0) += 1;
  EXPECT_TRUE(check(plan, Reach::Always).reachability_checked);
  EXPECT_FALSE(check(plan, Reach::Never).reachability_checked);
}

TEST(PlanChecker, RuleNamesAreDistinct) {
  const std::vector<PlanRule> rules = {PlanRule::ParentNotAdjacent,
                                       PlanRule::ReservoirNotBoundary,
                                       PlanRule::ParentCycle,
                                       PlanRule::RouteStartNotBoundary,
                                       PlanRule::RouteEntryTooHigh,
                                       PlanRule::RouteStepNotAdjacent,
                                       PlanRule::RouteStepTooSteep,
                                       PlanRule::StandNotAdjacent,
                                       PlanRule::AddHeightMismatch,
                                       PlanRule::RemoveHeightMismatch,
                                       PlanRule::RemoveFromGround,
                                       PlanRule::Unreachable,
                                       PlanRule::FinalHeightMismatch,
                                       PlanRule::Malformed,
                                       PlanRule::CarryWithoutBlock,
                                       PlanRule::CarryRouteStart,
                                       PlanRule::Stranded};
  std::vector<std::string> names;
  for (PlanRule r : rules) names.emplace_back(termes::sim::rule_name(r));
  for (const auto& n : names) EXPECT_NE(n, "?");
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
}

// ---------------------------------------------------------------------------
// Differential test: the checker keeps an incremental index of bad tree
// edges (a Fenwick tree over an Euler tour); a naive replay that walks every
// route from scratch must give the same first violation on random damage.

struct NaiveVerdict {
  int64_t action;
  PlanRule rule;
};

std::optional<NaiveVerdict> naive_check(const Plan& plan) {
  using termes::sim::WorldRules;
  const Grid& g = plan.workspace;
  const auto parent = [&](int32_t c) { return plan.parent[static_cast<size_t>(c)]; };
  for (int32_t c = 0; c < g.cells(); ++c) {
    const int32_t p = parent(c);
    if (p == kReservoir) {
      if (!g.is_boundary(c)) return NaiveVerdict{-1, PlanRule::ReservoirNotBoundary};
    } else if (p < 0 || p >= g.cells() || !g.adjacent(c, p)) {
      return NaiveVerdict{-1, PlanRule::ParentNotAdjacent};
    }
  }
  for (int32_t c = 0; c < g.cells(); ++c) {
    int32_t v = c, steps = 0;
    while (v != kReservoir && steps <= g.cells()) v = parent(v), ++steps;
    if (v != kReservoir) return NaiveVerdict{-1, PlanRule::ParentCycle};
  }
  HeightMap heights = plan.start();
  int32_t* h = heights.data();
  for (size_t i = 0; i < plan.actions.size(); ++i) {
    const Action& a = plan.actions[i];
    const auto n = static_cast<int64_t>(i);
    if (a.op == Op::Remove && h[a.cell] == 0) return NaiveVerdict{n, PlanRule::RemoveFromGround};
    std::vector<int32_t> route;
    if (a.has_route()) {
      const auto r = plan.route(a);
      route.assign(r.begin(), r.end());
      if (!route.empty() && !g.is_boundary(route[0]))
        return NaiveVerdict{n, PlanRule::RouteStartNotBoundary};
    } else {
      for (int32_t v = parent(a.cell); v != kReservoir; v = parent(v)) route.push_back(v);
      std::reverse(route.begin(), route.end());
    }
    if (!route.empty() && !WorldRules::can_enter(h[route[0]]))
      return NaiveVerdict{n, PlanRule::RouteEntryTooHigh};
    for (size_t k = 1; k < route.size(); ++k) {
      if (!g.adjacent(route[k - 1], route[k]))
        return NaiveVerdict{n, PlanRule::RouteStepNotAdjacent};
      if (!WorldRules::can_step(h[route[k - 1]], h[route[k]]))
        return NaiveVerdict{n, PlanRule::RouteStepTooSteep};
    }
    const int32_t stand = route.empty() ? kReservoir : route.back();
    if (stand == kReservoir ? !g.is_boundary(a.cell) : !g.adjacent(stand, a.cell))
      return NaiveVerdict{n, PlanRule::StandNotAdjacent};
    const int32_t hs = stand == kReservoir ? 0 : h[stand];
    if (a.op == Op::Add && !WorldRules::can_add(hs, h[a.cell]))
      return NaiveVerdict{n, PlanRule::AddHeightMismatch};
    if (a.op == Op::Remove && !WorldRules::can_remove(hs, h[a.cell]))
      return NaiveVerdict{n, PlanRule::RemoveHeightMismatch};
    h[a.cell] += a.op == Op::Add ? 1 : -1;
  }
  const HeightMap target = plan.target();
  if (heights != target) return NaiveVerdict{plan.operations(), PlanRule::FinalHeightMismatch};
  return std::nullopt;
}

TEST(PlanChecker, AgreesWithANaiveReplayOnRandomDamage) {
  termes::SplitMix64 rng(2024);
  int64_t illegal = 0, total = 0;
  for (TreeKind kind :
       {TreeKind::Rbr, TreeKind::Cbc, TreeKind::Mst, TreeKind::Rmst, TreeKind::Tbt}) {
    for (uint64_t seed = 1; seed <= 4; ++seed) {
      const Plan plan = make(kind, termes::random_structure(4, 4, 3, 0.25, seed));
      ASSERT_FALSE(naive_check(plan)) << "the naive replay rejects a legal plan";
      const Grid& g = plan.workspace;
      for (int trial = 0; trial < 40; ++trial) {
        Plan broken = plan;
        const auto n = static_cast<uint64_t>(broken.actions.size());
        const auto i = static_cast<size_t>(rng.below(n));
        switch (rng.below(5)) {
          case 0:
            if (i + 1 < broken.actions.size()) std::swap(broken.actions[i], broken.actions[i + 1]);
            break;
          case 1:
            broken.actions.erase(broken.actions.begin() + static_cast<std::ptrdiff_t>(i));
            break;
          case 2: {
            int32_t nb[4];
            const int k = g.neighbours(broken.actions[i].cell, nb);
            broken.actions[i].cell = nb[rng.below(static_cast<uint64_t>(k))];
            break;
          }
          case 3:
            broken.actions[i].op = broken.actions[i].op == Op::Add ? Op::Remove : Op::Add;
            break;
          default: {
            // Re-hang a random cell off a random neighbour (may make a cycle).
            const auto c = static_cast<int32_t>(rng.below(static_cast<uint64_t>(g.cells())));
            int32_t nb[4];
            const int k = g.neighbours(c, nb);
            broken.parent[static_cast<size_t>(c)] = nb[rng.below(static_cast<uint64_t>(k))];
            break;
          }
        }
        const auto expected = naive_check(broken);
        const PlanCheckResult got = check(broken, Reach::Always);
        ++total;
        ASSERT_EQ(got.ok(), !expected.has_value())
            << termes::planner::tree_name(kind) << ": " << got.message();
        if (expected) {
          ++illegal;
          EXPECT_EQ(got.violation->rule, expected->rule) << got.message();
          EXPECT_EQ(got.violation->action, expected->action) << got.message();
        }
      }
    }
  }
  EXPECT_GT(illegal, total / 2);  // the damage really does damage
}

}  // namespace

namespace termes::sim {
namespace {

// Regression: plans built in code (not read by parse_plan) used to be
// indexed out of range when their sizes were wrong.
TEST(PlanCheckerMalformed, WrongSizesAreReportedNotReadOutOfRange) {
  HeightMap one(1, 1);
  one(0, 0) = 2;
  const Plan good = planner::make_plan(one, {.tree = planner::TreeKind::Rbr});
  {
    Plan p = good;
    p.parent.pop_back();
    const auto r = check_plan(p);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.violation->rule, PlanRule::Malformed);
  }
  {
    Plan p = good;
    p.actions[1].cell = p.workspace.cells() + 5;
    const auto r = check_plan(p);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.violation->rule, PlanRule::Malformed);
    EXPECT_EQ(r.violation->action, 1);
  }
  {
    Plan p = good;
    p.initial = HeightMap::Zero(1, 1);
    const auto r = check_plan(p);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.violation->rule, PlanRule::Malformed);
  }
  {
    Plan p = good;
    p.route_cells = {0};
    p.actions[0].route_offset = 0;
    p.actions[0].route_length = 3;
    const auto r = check_plan(p);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.violation->rule, PlanRule::Malformed);
  }
}

}  // namespace
}  // namespace termes::sim

namespace termes::sim {
namespace {

// Regression (review): an explicit route that crosses its own target could
// leave the robot with no way out once the target changed height.
TEST(PlanCheckerStranded, ActingOnACellOfTheRouteMustLeaveAWayOut) {
  // 3x3: the ring is 3 high except (0, 1) at 1; the centre is at 1. The robot
  // enters at (0, 1), walks to the centre and adds on (0, 1), which rises to
  // 2: from the centre it can reach only cells higher than 1 on the boundary.
  Plan p;
  p.tree = "hand";
  p.workspace = Grid{3, 3};
  HeightMap start = HeightMap::Constant(3, 3, 3);
  start(0, 1) = 1;
  start(1, 1) = 1;
  p.initial = start;
  p.input = start;
  p.input(0, 1) = 2;
  p.parent = {kReservoir, kReservoir, kReservoir, kReservoir, 1,
              kReservoir, kReservoir, kReservoir, kReservoir};
  p.add_routed(Op::Add, 1, std::vector<int32_t>{1, 4});
  const auto r = check_plan(p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.violation->rule, PlanRule::Stranded);
  EXPECT_EQ(r.violation->action, 0);

  Plan ok = p;  // control: a low ring cell on the far side is a way out
  (*ok.initial)(1, 0) = 1;
  ok.input(1, 0) = 1;
  EXPECT_TRUE(check_plan(ok).ok()) << check_plan(ok).message();
}

}  // namespace
}  // namespace termes::sim
