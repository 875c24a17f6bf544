// The exact solver: known optima, legal plans, the bounds it must sit between
// (sum of heights below, the best tree plan above), and its refusals.
#include <algorithm>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/Matrices.hpp"
#include "termes/core/RandomStructure.hpp"
#include "termes/planner/ExactSolver.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/TreeKind.hpp"
#include "termes/planner/Workspace.hpp"
#include "termes/sim/PlanChecker.hpp"

namespace termes::planner {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

using termes::test::matrix;

HeightMap filled(int rows, int cols, int32_t h) { return HeightMap::Constant(rows, cols, h); }

int64_t best_tree_operations(const HeightMap& input) {
  int64_t best = std::numeric_limits<int64_t>::max();
  for (const TreeKind kind : all_tree_kinds())
    best = std::min(best, make_plan(input, {kind}).operations());
  return best;
}

// Tests judge the answer, not the speed: the expansion budget bounds the
// search, and the wall-clock one is made long enough that a loaded machine
// (ASan, parallel tests) cannot turn an optimum into "out of budget" (the
// 3x3 cube took 6 s alone and over 30 s beside a CI run).
ExactOptions patient(ExactOptions options) {
  options.time_limit_seconds = std::max(options.time_limit_seconds, 600.0);
  return options;
}

/// Solves, and checks everything an Optimal result promises.
ExactResult solve_and_check(const HeightMap& input, const ExactOptions& options = {}) {
  ExactResult r = solve_optimal(input, patient(options));
  EXPECT_EQ(r.status, ExactStatus::Optimal) << r.message;
  if (r.status != ExactStatus::Optimal) return r;
  const Plan& plan = r.plan;
  sim::PlanCheckOptions check;
  check.reachability = sim::PlanCheckOptions::Reachability::Always;
  const auto verdict = sim::check_plan(plan, check);
  EXPECT_TRUE(verdict.ok()) << verdict.message();
  EXPECT_EQ(plan.operations(), r.operations);
  EXPECT_EQ(plan.tree, "optimal");
  EXPECT_EQ(plan.input, input);
  EXPECT_EQ(plan.lower_bound, sum_of_heights(input));
  const Workspace ws = compute_workspace(input);
  EXPECT_EQ(plan.workspace.rows, ws.grid.rows);
  EXPECT_EQ(plan.workspace.cols, ws.grid.cols);
  EXPECT_EQ(plan.row_offset, ws.row_offset);
  EXPECT_EQ(plan.col_offset, ws.col_offset);
  for (const Action& a : plan.actions) {
    EXPECT_TRUE(a.has_route());
    if (a.route_length == 0) {
      EXPECT_TRUE(plan.workspace.is_boundary(a.cell));
    }
  }
  EXPECT_GE(r.operations, sum_of_heights(input));
  EXPECT_LE(r.operations, best_tree_operations(input));
  EXPECT_THAT(r.message, StartsWith("optimal: " + std::to_string(r.operations) + " operations"));
  return r;
}

TEST(ExactSolver, LoneTowerCostsHeightSquared) {
  for (int32_t h = 1; h <= 3; ++h) {
    const ExactResult r = solve_and_check(filled(1, 1, h));
    EXPECT_EQ(r.operations, h * h) << "h = " << h;
  }
}

TEST(ExactSolver, TwoByTwoColumnOfHeightThreeCosts18) {
  EXPECT_EQ(solve_and_check(filled(2, 2, 3)).operations, 18);
}

TEST(ExactSolver, ThreeByThreeCubeOfHeightThreeCosts33) {
  EXPECT_EQ(solve_and_check(filled(3, 3, 3)).operations, 33);
}

TEST(ExactSolver, SelfClimbablePyramidsCostTheirSumOfHeights) {
  // Ring first from the ground, then the centre from the ring.
  EXPECT_EQ(solve_and_check(matrix(3, 3, {1, 1, 1, 1, 2, 1, 1, 1, 1})).operations, 10);
  // 1 -> 2 -> 3 is a staircase the structure provides itself.
  EXPECT_EQ(solve_and_check(matrix(2, 2, {1, 2, 2, 3})).operations, 8);
}

TEST(ExactSolver, GapStaircaseCostsEightOnceTheRobotMustGetOut) {
  // [[0,1],[2,3]] can be built in 6 (its sum) if the robot may stay where it
  // ends: it places the 3 standing on the 2, and then neither cell has a
  // neighbour it can step down to. A robot must leave to fetch blocks and
  // end off the grid, so the optimum is 8, which the tree planners reach.
  const HeightMap gap = matrix(2, 2, {0, 1, 2, 3});
  EXPECT_EQ(solve_and_check(gap).operations, 8);
  EXPECT_EQ(make_plan(gap, {.tree = TreeKind::Rbr}).operations(), 8);
}

TEST(ExactSolver, FindsPlansThatNoTreeFinds) {
  // The 3 needs a standing spot at 2; every neighbour has a target of at
  // most 1, so one block must go up and come down again: at least 6 + 2,
  // and raising the 1 to 2 from the 2 (at 1), placing the top, then
  // lowering it and finishing the 2 from it does it in 8. Every tree
  // strategy needed 10 when this was written.
  EXPECT_EQ(solve_and_check(matrix(2, 2, {1, 3, 2, 0})).operations, 8);
}

TEST(ExactSolver, EmptyStructureNeedsNothing) {
  const ExactResult r = solve_and_check(filled(2, 2, 0));
  EXPECT_EQ(r.operations, 0);
  EXPECT_TRUE(r.plan.actions.empty());
}

TEST(ExactSolver, SmallShapesSitBetweenSumOfHeightsAndBestTree) {
  // Every 1x2 with heights in 0..3, and 1x3 with a last cell of 0 or 3
  // (solve_and_check asserts the bounds).
  for (int32_t a = 0; a <= 3; ++a)
    for (int32_t b = 0; b <= 3; ++b) {
      solve_and_check(matrix(1, 2, {a, b}));
      for (int32_t c = 0; c <= 3; c += 3) solve_and_check(matrix(1, 3, {a, b, c}));
    }
}

TEST(ExactSolver, RandomTinyInstancesSitBetweenTheBounds) {
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE(seed);
    solve_and_check(random_structure(2, 2, 3, 0.25, seed));
  }
}

TEST(ExactSolver, IsDeterministic) {
  const HeightMap input = matrix(2, 2, {0, 1, 2, 3});
  const ExactResult a = solve_optimal(input), b = solve_optimal(input);
  ASSERT_EQ(a.status, ExactStatus::Optimal);
  EXPECT_EQ(a.expanded, b.expanded);
  ASSERT_EQ(a.plan.actions.size(), b.plan.actions.size());
  for (size_t i = 0; i < a.plan.actions.size(); ++i) {
    EXPECT_EQ(a.plan.actions[i].cell, b.plan.actions[i].cell);
    EXPECT_EQ(a.plan.actions[i].op, b.plan.actions[i].op);
  }
  EXPECT_EQ(a.plan.route_cells, b.plan.route_cells);
}

TEST(ExactSolver, RefusesInputsAboveTheSizeLimits) {
  const ExactResult wide = solve_optimal(filled(4, 4, 1));
  EXPECT_EQ(wide.status, ExactStatus::TooLarge);
  EXPECT_EQ(wide.operations, -1);
  EXPECT_EQ(wide.expanded, 0);
  EXPECT_THAT(wide.message, HasSubstr("max_input_cells = 9"));
  EXPECT_THAT(wide.message, HasSubstr("16 cells"));

  const ExactResult tall = solve_optimal(filled(1, 1, 4));
  EXPECT_EQ(tall.status, ExactStatus::TooLarge);
  EXPECT_THAT(tall.message, HasSubstr("max_height = 3"));
  EXPECT_THAT(tall.message, HasSubstr("height 4"));

  // The limits are options, not constants...
  ExactOptions roomy;
  roomy.max_height = 4;
  EXPECT_EQ(solve_and_check(filled(1, 1, 4), roomy).operations, 16);

  // ...but the workspace has a hard limit of its own.
  ExactOptions reckless;
  reckless.max_height = 100;
  const ExactResult huge = solve_optimal(filled(1, 1, 10), reckless);
  EXPECT_EQ(huge.status, ExactStatus::TooLarge);
  EXPECT_THAT(huge.message, HasSubstr("workspace would have 361 cells"));
}

TEST(ExactSolver, GivesUpWhenTheBudgetRunsOut) {
  ExactOptions options;
  options.max_expansions = 10;
  const ExactResult r = solve_optimal(filled(2, 2, 3), options);
  EXPECT_EQ(r.status, ExactStatus::OutOfBudget);
  EXPECT_EQ(r.operations, -1);
  EXPECT_EQ(r.expanded, 10);
  EXPECT_TRUE(r.plan.actions.empty());
  EXPECT_THAT(r.message, HasSubstr("max_expansions = 10"));

  ExactOptions no_time;
  no_time.time_limit_seconds = 0.0;
  const ExactResult t = solve_optimal(filled(2, 2, 3), no_time);
  EXPECT_EQ(t.status, ExactStatus::OutOfBudget);
  EXPECT_THAT(t.message, HasSubstr("time_limit_seconds"));
}

}  // namespace
}  // namespace termes::planner
