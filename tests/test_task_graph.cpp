// The task DAG: its hazard edges must make every order that respects them
// legal, and its bounds must be bounds.
#include <gtest/gtest.h>

#include <algorithm>

#include "support/Matrices.hpp"
#include "termes/core/RandomStructure.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/TaskGraph.hpp"
#include "termes/sim/PlanChecker.hpp"

namespace termes {
namespace {

using planner::TaskGraph;

// Reorders the plan's actions along a random linear extension of the task
// DAG: a different random ready task each time, its trips in order.
Plan random_linear_extension(const Plan& plan, const TaskGraph& g, uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<int32_t> waiting(g.predecessor_count);
  std::vector<int32_t> ready;
  for (size_t t = 0; t < g.tasks.size(); ++t)
    if (waiting[t] == 0) ready.push_back(static_cast<int32_t>(t));
  Plan out = plan;
  out.actions.clear();
  while (!ready.empty()) {
    const size_t pick = rng.below(ready.size());
    const int32_t t = ready[pick];
    ready.erase(ready.begin() + static_cast<std::ptrdiff_t>(pick));
    const auto& task = g.tasks[t];
    for (int32_t i = 0; i < task.trip_count; ++i)
      out.actions.push_back(plan.actions[g.trips[task.first_trip + i].action]);
    for (int32_t s : g.successors_of(t))
      if (--waiting[s] == 0) ready.push_back(s);
  }
  return out;
}

TEST(TaskGraph, EveryOrderTheEdgesAllowIsALegalPlan) {
  int64_t reordered = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const HeightMap input = random_structure(5, 5, 4, 0.4, seed);
    const Plan plan = planner::make_plan(input);
    for (int32_t grain : {1, 3}) {
      const TaskGraph g = planner::build_task_graph(plan, {.max_trips_per_task = grain});
      for (uint64_t order = 0; order < 5; ++order) {
        const Plan shuffled = random_linear_extension(plan, g, seed * 977 + order);
        ASSERT_EQ(shuffled.actions.size(), plan.actions.size());
        const auto check = sim::check_plan(shuffled);
        ASSERT_TRUE(check.ok()) << "seed " << seed << " grain " << grain << ": " << check.message();
        bool same = true;
        for (size_t i = 0; i < plan.actions.size() && same; ++i)
          same = plan.actions[i].cell == shuffled.actions[i].cell &&
                 plan.actions[i].op == shuffled.actions[i].op;
        reordered += same ? 0 : 1;
      }
    }
  }
  // The test means something only if the DAG really allows other orders.
  EXPECT_GT(reordered, 100);
}

TEST(TaskGraph, TasksAreRunsOfOneOperationInPlanOrder) {
  const Plan plan = planner::make_plan(random_structure(6, 6, 5, 0.3, 7));
  for (int32_t grain : {1, 2, 8}) {
    const TaskGraph g = planner::build_task_graph(plan, {.max_trips_per_task = grain});
    int64_t next = 0;
    for (size_t t = 0; t < g.tasks.size(); ++t) {
      const auto& task = g.tasks[t];
      EXPECT_EQ(task.first_trip, next);
      EXPECT_LE(task.trip_count, grain);
      for (int32_t i = 0; i < task.trip_count; ++i)
        EXPECT_EQ(g.trips[task.first_trip + i].op, task.op);
      next += task.trip_count;
      for (int32_t s : g.successors_of(static_cast<int32_t>(t))) EXPECT_GT(s, int32_t(t));
      EXPECT_GE(task.priority, task.work_ticks);
    }
    EXPECT_EQ(next, plan.operations());
    if (grain == 1) {
      EXPECT_EQ(g.tasks.size(), plan.actions.size());
    }
    if (grain == 8) {
      EXPECT_LT(g.tasks.size(), plan.actions.size());
    }
  }
}

TEST(TaskGraph, BoundsOfALoneTower) {
  // A lone tower of height 3: 9 operations. Its cell takes 3 actions in
  // order, and no trip is shorter than entering, acting and leaving.
  const Plan plan = planner::make_plan(test::matrix({{3}}));
  const TaskGraph g = planner::build_task_graph(plan);
  EXPECT_EQ(g.trips.size(), 9u);
  for (const auto& t : g.trips) EXPECT_LE(t.min_ticks, t.plan_ticks);
  EXPECT_LE(g.total_min_ticks, g.total_plan_ticks);
  EXPECT_GE(g.cell_chain_ticks, 3);
  EXPECT_EQ(g.makespan_lower_bound(1), std::max(g.cell_chain_ticks, g.total_min_ticks));
  EXPECT_EQ(g.makespan_lower_bound(1000), g.cell_chain_ticks);
  EXPECT_GE(g.critical_path_ticks, g.tasks.back().work_ticks);
}

TEST(TaskGraph, ShortestWalksFollowTheHeightsCellsCanHave) {
  // Every trip's bound is at least the geometric one (distance from the
  // boundary, one block of climb per move), and on the Eiffel Tower, whose
  // spire is reached only over ramp cells, the terrain makes it longer.
  const Plan plan =
      planner::make_plan(read_structure(std::string(TERMES_DATA_DIR) + "/eiffel.txt"));
  const TaskGraph g = planner::build_task_graph(plan);
  const Grid& grid = plan.workspace;
  int64_t geometric_total = 0;
  for (const auto& t : g.trips) {
    if (t.min_in == 0) {
      geometric_total += t.min_ticks;
      continue;
    }
    const int32_t stand = t.op == Op::Add ? t.height : t.height - 1;
    int32_t nb[4], best = grid.rows + grid.cols;
    for (int i = 0, k = grid.neighbours(t.cell, nb); i < k; ++i) {
      const int32_t r = grid.row(nb[i]), c = grid.col(nb[i]);
      const int32_t edge = std::min({r, c, grid.rows - 1 - r, grid.cols - 1 - c});
      best = std::min(best, 1 + std::max(edge, stand - 1));
    }
    EXPECT_GE(t.min_in, best);
    EXPECT_LE(t.min_ticks, t.plan_ticks);
    geometric_total += 2 * best + 1;
  }
  EXPECT_GT(g.total_min_ticks, geometric_total);
}

}  // namespace
}  // namespace termes
