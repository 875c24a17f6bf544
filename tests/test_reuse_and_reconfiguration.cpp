// Block reuse and reconfiguration from a non-empty start.
#include <gtest/gtest.h>

#include "termes/core/InputError.hpp"
#include "termes/core/PlanFile.hpp"
#include "termes/core/RandomStructure.hpp"
#include "termes/planner/BlockReuse.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/Reconfiguration.hpp"
#include "termes/sim/PlanChecker.hpp"

namespace termes::planner {
namespace {

using sim::PlanRule;
constexpr auto kRoutesOnly =
    sim::PlanCheckOptions{.reachability = sim::PlanCheckOptions::Reachability::Never};

HeightMap random_instance(SplitMix64& rng, int32_t rows, int32_t cols) {
  return random_structure(rows, cols, static_cast<int32_t>(1 + rng.below(8)),
                          static_cast<double>(rng.below(90)) / 100.0, rng.next());
}

TEST(BlockReuse, ShortCircuitedPlansStayLegalAndNeverTravelMore) {
  SplitMix64 rng(11);
  int64_t carried = 0;
  for (int i = 0; i < 1000; ++i) {
    const HeightMap input = random_instance(rng, static_cast<int32_t>(1 + rng.below(7)),
                                            static_cast<int32_t>(1 + rng.below(7)));
    Plan plan = make_plan(input, {.tree = i % 2 ? TreeKind::Rmst : TreeKind::Mst});
    const TravelStats before = travel_stats(plan);
    const int64_t chains = short_circuit(plan);
    carried += chains;
    const TravelStats after = travel_stats(plan);
    const auto result = sim::check_plan(plan, kRoutesOnly);
    ASSERT_TRUE(result.ok()) << "instance " << i << ": " << result.message();
    EXPECT_LE(after.trips, before.trips);
    EXPECT_LE(after.distance, before.distance);
    EXPECT_EQ(before.trips - after.trips, chains);     // each carry saves one trip
    EXPECT_EQ(after.peak_blocks, before.peak_blocks);  // carrying never needs more blocks
  }
  EXPECT_GT(carried, 0) << "the pass should find some removal directly followed by an addition";
}

TEST(BlockReuse, CarriedPlansRoundTripThroughTheFileFormat) {
  Plan plan = make_plan(random_structure(8, 8, 10, 0.3, 5), {.tree = TreeKind::Rmst});
  ASSERT_GT(short_circuit(plan), 0);
  const Plan back = parse_plan(format_plan(plan), "mem");
  ASSERT_EQ(back.actions.size(), plan.actions.size());
  for (size_t i = 0; i < plan.actions.size(); ++i)
    EXPECT_EQ(back.actions[i].carry, plan.actions[i].carry);
  EXPECT_TRUE(sim::check_plan(back).ok());
}

TEST(BlockReuse, TheCheckerRejectsBadCarries) {
  Plan plan = make_plan(random_structure(8, 8, 10, 0.3, 5), {.tree = TreeKind::Rmst});
  ASSERT_GT(short_circuit(plan), 0);
  size_t k = 0;
  while (!plan.actions[k].carry) ++k;
  {
    Plan p = plan;  // the carry route starts somewhere the robot is not
    const Action& prev = plan.actions[k - 1];
    const int32_t prev_stand = prev.has_route() ? plan.route(prev).back() : plan.parent[prev.cell];
    const int32_t elsewhere = prev_stand == 0 ? p.workspace.cells() - 1 : 0;
    p.route_cells.push_back(elsewhere);
    p.actions[k].route_offset = static_cast<int32_t>(p.route_cells.size()) - 1;
    p.actions[k].route_length = 1;
    const auto r = sim::check_plan(p);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.violation->rule, PlanRule::CarryRouteStart);
    EXPECT_EQ(r.violation->action, static_cast<int64_t>(k));
  }
  {
    Plan p = plan;  // a carry with no block in hand: it does not follow a removal
    size_t j = 0;
    while (plan.actions[j].op != Op::Add || (j > 0 && plan.actions[j - 1].op == Op::Remove)) ++j;
    p.actions[j].carry = true;
    p.actions[j].route_offset = 0;
    p.actions[j].route_length = 1;
    const auto r = sim::check_plan(p);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.violation->rule, PlanRule::CarryWithoutBlock);
    EXPECT_EQ(r.violation->action, static_cast<int64_t>(j));
  }
}

TEST(BlockReuse, PeakBlocksIsTheReservoirNeeded) {
  HeightMap one(1, 1);
  one(0, 0) = 3;
  const Plan plan = make_plan(one, {.tree = TreeKind::Rbr});
  int64_t out = 0, peak = 0;
  for (const Action& a : plan.actions) peak = std::max(peak, out += a.op == Op::Add ? 1 : -1);
  EXPECT_EQ(travel_stats(plan).peak_blocks, peak);
  EXPECT_EQ(peak, 6);  // the tower's 3 and the ramp's 2 + 1, before the ramp comes down
}

TEST(Reconfiguration, RoundTripsAreLegalInBothDirections) {
  SplitMix64 rng(23);
  for (int i = 0; i < 1000; ++i) {
    const auto rows = static_cast<int32_t>(1 + rng.below(6)),
               cols = static_cast<int32_t>(1 + rng.below(6));
    const HeightMap a = random_instance(rng, rows, cols), b = random_instance(rng, rows, cols);
    const TreeKind kind =
        i % 3 == 0 ? TreeKind::Tbt : (i % 3 == 1 ? TreeKind::Mst : TreeKind::Rmst);
    for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
      Plan plan = plan_reconfiguration(from, to, {.tree = kind});
      ASSERT_TRUE(plan.initial.has_value());
      const auto r = sim::check_plan(plan, kRoutesOnly);
      ASSERT_TRUE(r.ok()) << "instance " << i << ": " << r.message();
      EXPECT_GE(plan.operations(), plan.lower_bound);
      short_circuit(plan);
      ASSERT_TRUE(sim::check_plan(plan, kRoutesOnly).ok()) << "after reuse, instance " << i;
    }
  }
}

TEST(Reconfiguration, IntoItselfCostsNothing) {
  const HeightMap a = random_structure(6, 6, 9, 0.4, 3);
  for (TreeKind k : {TreeKind::Rbr, TreeKind::Mst, TreeKind::Rmst, TreeKind::Tbt}) {
    const Plan plan = plan_reconfiguration(a, a, {.tree = k});
    EXPECT_EQ(plan.operations(), 0) << tree_name(k);
    EXPECT_TRUE(sim::check_plan(plan).ok());
  }
}

TEST(Reconfiguration, PlanFileKeepsTheInitialState) {
  const HeightMap a = random_structure(4, 5, 6, 0.3, 8), b = random_structure(4, 5, 6, 0.3, 9);
  const Plan plan = plan_reconfiguration(a, b);
  const Plan back = parse_plan(format_plan(plan), "mem");
  ASSERT_TRUE(back.initial.has_value());
  EXPECT_EQ(*back.initial, *plan.initial);
  EXPECT_TRUE(sim::check_plan(back).ok());
}

TEST(Reconfiguration, DifferentSizesAreAnInputError) {
  EXPECT_THROW(plan_reconfiguration(HeightMap::Zero(2, 2), HeightMap::Zero(2, 3)), InputError);
}

}  // namespace
}  // namespace termes::planner
