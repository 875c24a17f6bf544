// The uncongested makespan: a yardstick between LB_K and the simulated
// team, so it must never fall below the bound, and with one robot it is
// exactly the bound's sum of shortest trips.
#include <gtest/gtest.h>

#include "termes/core/RandomStructure.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/TaskGraph.hpp"
#include "termes/planner/UncongestedSchedule.hpp"

namespace termes {
namespace {

TEST(UncongestedSchedule, OneRobotWalksEveryShortestTripInTurn) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const Plan plan = planner::make_plan(random_structure(5, 5, 4, 0.5, seed));
    for (int32_t grain : {1, 4}) {
      const auto g = planner::build_task_graph(plan, {.max_trips_per_task = grain});
      EXPECT_EQ(planner::uncongested_makespan(g, 1), g.total_min_ticks)
          << "seed " << seed << " grain " << grain;
    }
  }
}

TEST(UncongestedSchedule, NeverBeatsTheLowerBound) {
  int64_t above = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const Plan plan = planner::make_plan(random_structure(6, 6, 5, 0.6, seed));
    for (int32_t grain : {1, 3}) {
      const auto g = planner::build_task_graph(plan, {.max_trips_per_task = grain});
      for (int32_t k : {1, 2, 3, 5, 8, 32}) {
        const int64_t u = planner::uncongested_makespan(g, k);
        ASSERT_GE(u, g.makespan_lower_bound(k)) << "seed " << seed << " K " << k;
        above += u > g.makespan_lower_bound(k) ? 1 : 0;
      }
    }
  }
  EXPECT_GT(above, 0) << "the DAG never held a team back: the test lost its teeth";
}

TEST(UncongestedSchedule, IndependentTripsRunSideBySide) {
  // Two blocks placed from the reservoir, one tick each, on unrelated cells.
  const Plan plan = planner::make_plan(parse_structure("1 0 1\n", "two"));
  const auto g = planner::build_task_graph(plan);
  ASSERT_EQ(g.trips.size(), 2u);
  EXPECT_EQ(planner::uncongested_makespan(g, 1), 2);
  EXPECT_EQ(planner::uncongested_makespan(g, 2), 1);
  EXPECT_EQ(planner::uncongested_makespan(g, 5), 1);
}

}  // namespace
}  // namespace termes
