// Tree local search: incremental evaluation against full recomputation,
// legality of searched plans, determinism under a fixed iteration budget.
#include <gtest/gtest.h>

#include "termes/core/RandomStructure.hpp"
#include "termes/planner/IncrementalTree.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/RootedTree.hpp"
#include "termes/sim/PlanChecker.hpp"

namespace termes::planner {
namespace {

HeightMap instance(uint64_t seed) {
  SplitMix64 rng(seed);
  const auto rows = static_cast<int32_t>(1 + rng.below(8));
  const auto cols = static_cast<int32_t>(1 + rng.below(8));
  return random_structure(rows, cols, static_cast<int32_t>(1 + rng.below(10)),
                          static_cast<double>(rng.below(90)) / 100.0, seed);
}

TEST(IncrementalTree, MatchesFullRecomputationAfterEveryMove) {
  for (InnerLoop mode : {InnerLoop::PhaseOffsets, InnerLoop::Paper}) {
    for (uint64_t seed = 1; seed <= 40; ++seed) {
      const Workspace ws = compute_workspace(instance(seed));
      IncrementalTree tree(ws.grid, ws.target, build_tree(ws, TreeKind::Rmst), {.mode = mode});
      ASSERT_EQ(tree.cost(), tree.full_cost());
      SplitMix64 rng(seed);
      for (int step = 0; step < 150; ++step) {
        const int64_t before = tree.cost();
        if (!tree.random_move(rng)) continue;
        ASSERT_NO_THROW(RootedTree{tree.parent_array()}) << "the move broke the tree";
        ASSERT_EQ(tree.cost(), tree.full_cost()) << "seed " << seed << " step " << step;
        if (rng.below(2)) {
          tree.undo();
          ASSERT_EQ(tree.cost(), before);
          ASSERT_EQ(tree.cost(), tree.full_cost())
              << "after undo, seed " << seed << " step " << step;
        } else {
          tree.commit();
        }
      }
    }
  }
}

TEST(TreeSearch, PlansPassTheCheckerAndNeverLoseToTheirSeed) {
  for (uint64_t seed = 1; seed <= 1000; ++seed) {
    const HeightMap input = instance(seed * 7919);
    PlannerOptions options{.tree = TreeKind::Search};
    options.search.iterations = 60;
    options.search.threads = 2;
    options.search.seed = seed;
    PlanReport report;
    const Plan plan = make_plan(input, options, &report);
    ASSERT_TRUE(report.search.has_value());
    const auto result =
        sim::check_plan(plan, {.reachability = sim::PlanCheckOptions::Reachability::Never});
    ASSERT_TRUE(result.ok()) << "seed " << seed << ": " << result.message();
    EXPECT_LE(plan.operations(), report.search->cost);
    EXPECT_LE(report.search->cost, report.search->seed_cost);
    EXPECT_LE(plan.operations(), make_plan(input, {.tree = TreeKind::Rmst}).operations());
  }
}

TEST(TreeSearch, SameSeedAndIterationsGiveTheSamePlan) {
  const HeightMap input = random_structure(8, 8, 12, 0.4, 99);
  PlannerOptions options{.tree = TreeKind::Search};
  options.search.iterations = 3000;
  options.search.seed = 5;
  const Plan a = make_plan(input, options);
  const Plan b = make_plan(input, options);
  EXPECT_EQ(a.parent, b.parent);
  ASSERT_EQ(a.actions.size(), b.actions.size());
  for (size_t i = 0; i < a.actions.size(); ++i) {
    EXPECT_EQ(a.actions[i].cell, b.actions[i].cell);
    EXPECT_EQ(a.actions[i].op, b.actions[i].op);
  }
  options.search.threads = 1;
  const Plan c = make_plan(input, options);
  EXPECT_EQ(c.parent, make_plan(input, options).parent);
}

TEST(TreeSearch, FindsBetterTreesThanRmst) {
  // Not a speed test: a fixed budget, and a quality floor well inside what
  // the search reaches on Table 1 instances.
  const HeightMap input = random_structure(10, 10, 15, 0.5, 50000);
  PlannerOptions options{.tree = TreeKind::Search};
  options.search.iterations = 20000;
  const int64_t searched = make_plan(input, options).operations();
  const int64_t rmst =
      make_plan(input, {.tree = TreeKind::Rmst, .inner = {.mode = InnerLoop::Paper}}).operations();
  EXPECT_LT(searched, rmst * 9 / 10) << "searched " << searched << " rmst " << rmst;
}

}  // namespace
}  // namespace termes::planner
