// trim_workspace: the same actions on a smaller workspace, still legal for
// one robot and for a team, never with longer walks.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "termes/core/InputError.hpp"
#include "termes/core/RandomStructure.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/planner/BlockReuse.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/Reconfiguration.hpp"
#include "termes/planner/TrimmedWorkspace.hpp"
#include "termes/sim/PlanChecker.hpp"
#include "termes/sim/ScheduleChecker.hpp"
#include "termes/sim/Simulator.hpp"

namespace termes::planner {
namespace {

HeightMap model(const std::string& name) {
  return read_structure((std::filesystem::path(TERMES_DATA_DIR) / name).string());
}

// The trimmed plan is legal, does the same block actions at the same input
// cells, and walks no further; returns it.
Plan expect_same_plan_trimmed(const Plan& plan, const std::string& what) {
  const Plan t = trim_workspace(plan);
  const auto verdict = sim::check_plan(t);
  EXPECT_TRUE(verdict.ok()) << what << ": " << verdict.message();
  EXPECT_LE(t.workspace.rows, plan.workspace.rows) << what;
  EXPECT_LE(t.workspace.cols, plan.workspace.cols) << what;
  EXPECT_EQ(t.target().sum(), plan.target().sum()) << what;
  EXPECT_EQ(t.lower_bound, plan.lower_bound) << what;
  EXPECT_EQ(t.input, plan.input) << what;
  EXPECT_EQ(t.actions.size(), plan.actions.size()) << what;
  // The cells keep their place relative to the input.
  const int32_t dr = plan.row_offset - t.row_offset, dc = plan.col_offset - t.col_offset;
  for (size_t i = 0; i < plan.actions.size() && i < t.actions.size(); ++i) {
    const Action &a = plan.actions[i], &b = t.actions[i];
    EXPECT_EQ(a.op, b.op) << what << ", action " << i;
    EXPECT_EQ(a.carry, b.carry) << what << ", action " << i;
    EXPECT_EQ(plan.workspace.row(a.cell), t.workspace.row(b.cell) + dr) << what << ", action " << i;
    EXPECT_EQ(plan.workspace.col(a.cell), t.workspace.col(b.cell) + dc) << what << ", action " << i;
  }
  const TravelStats before = travel_stats(plan), after = travel_stats(t);
  EXPECT_EQ(after.trips, before.trips) << what;
  EXPECT_LE(after.distance, before.distance) << what;
  return t;
}

TEST(TrimmedWorkspace, BundledModelsKeepTheirActionsOnEveryTree) {
  for (const auto& entry : std::filesystem::directory_iterator(TERMES_DATA_DIR)) {
    if (entry.path().extension() != ".txt") continue;
    const HeightMap input = read_structure(entry.path().string());
    for (TreeKind kind : {TreeKind::Tbt, TreeKind::Rbr, TreeKind::RbrLast, TreeKind::Cbc,
                          TreeKind::CbcLast, TreeKind::Mst, TreeKind::Rmst}) {
      const std::string what =
          entry.path().filename().string() + " " + std::string(tree_name(kind));
      const Plan t = expect_same_plan_trimmed(make_plan(input, {.tree = kind}), what);
      // Trimming again finds nothing more to cut.
      const Plan again = trim_workspace(t);
      EXPECT_EQ(again.workspace.rows, t.workspace.rows) << what;
      EXPECT_EQ(again.workspace.cols, t.workspace.cols) << what;
    }
  }
}

TEST(TrimmedWorkspace, ShrinksThePaddingTheRampsNeverUse) {
  // Algorithm 1 pads the 15-block spire by 14 cells; rmst's ramps reach
  // far less, so the walks from the reservoir get shorter.
  const Plan plan = make_plan(model("eiffel.txt"), {.tree = TreeKind::Rmst});
  ASSERT_EQ(plan.workspace.rows, 29);
  const Plan t = expect_same_plan_trimmed(plan, "eiffel rmst");
  EXPECT_LT(t.workspace.cells(), plan.workspace.cells() / 2);
  EXPECT_LT(travel_stats(t).distance, travel_stats(plan).distance);
  // The plan's own tree walks wind along its ramps; the robots' shortest
  // walks in from the nearer reservoir gain far more.
  const int64_t far = sim::simulate(plan, {.robots = 1}).schedule.makespan;
  const int64_t near = sim::simulate(t, {.robots = 1}).schedule.makespan;
  EXPECT_LT(3 * near, 2 * far);
  // make_plan does the same when asked.
  const Plan asked = make_plan(model("eiffel.txt"), {.tree = TreeKind::Rmst, .trim = true});
  EXPECT_EQ(asked.workspace.rows, t.workspace.rows);
  EXPECT_EQ(asked.workspace.cols, t.workspace.cols);
  EXPECT_EQ(travel_stats(asked).distance, travel_stats(t).distance);
}

TEST(TrimmedWorkspace, LeavesAPlanThatFillsItsWorkspaceAlone) {
  // Giza's steps need no padding: Algorithm 1 adds none, and none is cut.
  const Plan plan = make_plan(model("giza.txt"), {.tree = TreeKind::Rmst});
  const Plan t = expect_same_plan_trimmed(plan, "giza");
  EXPECT_EQ(t.workspace.rows, plan.workspace.rows);
  EXPECT_EQ(t.workspace.cols, plan.workspace.cols);
  EXPECT_EQ(t.parent, plan.parent);
}

TEST(TrimmedWorkspace, RandomPlansWithRoutesAndCarriesStayLegal) {
  // Reconfiguration plans walk explicit routes in from the padded frame,
  // and reuse adds carried blocks whose routes never touch the reservoir.
  SplitMix64 rng(23);
  int64_t shrunk = 0;
  for (int i = 0; i < 150; ++i) {
    const auto rows = static_cast<int32_t>(2 + rng.below(6));
    const auto cols = static_cast<int32_t>(2 + rng.below(6));
    const HeightMap from = random_structure(rows, cols, static_cast<int32_t>(1 + rng.below(7)),
                                            static_cast<double>(rng.below(80)) / 100.0, rng.next());
    const HeightMap to = random_structure(rows, cols, static_cast<int32_t>(1 + rng.below(7)),
                                          static_cast<double>(rng.below(80)) / 100.0, rng.next());
    const std::string what = "instance " + std::to_string(i);
    Plan plan = i % 3 == 0 ? make_plan(to, {.tree = TreeKind::Mst})
                           : plan_reconfiguration(from, to, {.tree = TreeKind::Rmst});
    if (i % 2) short_circuit(plan);
    const Plan t = expect_same_plan_trimmed(plan, what);
    if (t.workspace.cells() < plan.workspace.cells()) ++shrunk;
    if (i % 2) {  // reuse first, or trim first: both legal
      Plan other = trim_workspace(plan_reconfiguration(from, to, {.tree = TreeKind::Rmst}));
      short_circuit(other);
      const auto verdict = sim::check_plan(other);
      EXPECT_TRUE(verdict.ok()) << what << " trimmed, then reused: " << verdict.message();
    }
  }
  EXPECT_GT(shrunk, 100) << "random instances are padded for ramps they rarely build";
}

TEST(TrimmedWorkspace, TeamsBuildTrimmedPlansLegally) {
  SplitMix64 rng(5);
  for (int i = 0; i < 12; ++i) {
    const HeightMap input =
        random_structure(6, 6, static_cast<int32_t>(2 + rng.below(6)),
                         static_cast<double>(rng.below(70)) / 100.0, rng.next());
    const Plan plan = make_plan(input, {.tree = TreeKind::Rmst, .trim = true});
    for (int32_t robots : {1, 3, 5}) {
      const auto res = sim::simulate(plan, {.robots = robots});
      const auto check = sim::check_schedule(res.schedule);
      EXPECT_TRUE(check.ok()) << "instance " << i << ", " << robots
                              << " robots: " << check.message();
      EXPECT_EQ(check.operations, plan.operations());
      EXPECT_EQ(res.schedule.workspace.rows, plan.workspace.rows);
    }
  }
}

TEST(TrimmedWorkspace, TrimmedBuildsResumeAfterRestarts) {
  // A restart replans from the world as it stands (plan_resumption) when
  // the rest of the plan does not replay. The default tree may have no room
  // on a trimmed workspace for the ramps a state needs (seeds 20 and 21 here
  // used to exit with "too close to the edge for a ramp"); the plan's own
  // tree, or another, does.
  int64_t resumed = 0;
  for (uint64_t seed : {3, 7, 20, 21}) {
    const Plan plan =
        make_plan(random_structure(8, 8, 9, 0.4, seed), {.tree = TreeKind::Rmst, .trim = true});
    const int64_t makespan = sim::simulate(plan, {.robots = 4}).schedule.makespan;
    sim::SimOptions opts{.robots = 4};
    for (int64_t t = 20; t < makespan; t += 40)
      opts.changes.push_back({t, sim::TeamChange::Kind::Restart});
    sim::SimResult res;
    ASSERT_NO_THROW(res = sim::simulate(plan, opts)) << "seed " << seed;
    const auto check = sim::check_schedule(res.schedule);
    EXPECT_TRUE(check.ok()) << "seed " << seed << ": " << check.message();
    EXPECT_EQ(res.schedule.workspace.rows, plan.workspace.rows);
    resumed += res.resumptions;
  }
  EXPECT_GT(resumed, 20);
}

TEST(Resumption, SaysWhichTowerHasNoRoomForItsRamp) {
  // A 4-high tower on the middle row of a 3-row workspace: no tree has room
  // for its ramp, and the error names the cell.
  HeightMap row = HeightMap::Ones(1, 5);
  row(0, 2) = 2;  // padded by one cell all round
  const Plan plan = make_plan(row, {.tree = TreeKind::Rmst, .trim = true});
  ASSERT_EQ(plan.workspace.rows, 3);
  const int32_t r = plan.row_offset, c = plan.col_offset + 2;
  ASSERT_EQ(r, 1);
  HeightMap h = plan.target();
  h(r, c) = 4;
  try {
    plan_resumption(plan, h);
    ADD_FAILURE() << "a resumption without room for a ramp";
  } catch (const InputError& e) {
    const std::string expected = "cell (1, " + std::to_string(c) + ") is 4 high";
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
  // One block less, and a tree with room exists.
  h(r, c) = 2;
  const Plan rest = plan_resumption(plan, h);
  EXPECT_TRUE(sim::check_plan(rest).ok()) << sim::check_plan(rest).message();
}

}  // namespace
}  // namespace termes::planner
