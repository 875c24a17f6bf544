// Algorithms 2-6 on cases worked by hand.
#include <gtest/gtest.h>

#include <tuple>

#include "termes/planner/MarkerLists.hpp"
#include "termes/planner/PlanGeneration.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/SpanningTrees.hpp"
#include "termes/sim/PlanChecker.hpp"

namespace termes::planner {
namespace {

constexpr int32_t S = kReservoir;

std::vector<int32_t> list_of(const MarkerLists& m, int32_t node) {
  const auto l = m.of(node);
  return {l.begin(), l.end()};
}

// The 3x3 case, worked by hand. Heights:     Tree (a snake, then a fork):
//   1 2 0                                    S -> (2,0) -> (1,0) -> (0,0) -> (0,1) -> (0,2)
//   0 3 0                                                               (0,1) -> (1,1) -> (2,1)
//   0 0 2                                                                        (1,1) -> (1,2) ->
//   (2,2)
// Bottom-up with Algorithm 3 (paper's 1-based i; even i: max(prev, max child - 1),
// odd i: min(prev, min child); then step 5 makes h the last marker):
//   (0,2), (2,1): leaves of height 0         -> [0 0]
//   (2,2): leaf of height 2                  -> [0 2]
//   (1,2): h 0, child [0 2]: L2 = max(0, 1) = 1; 1 > h so append 0      -> [0 1 0]
//   (1,1): h 3, kids [0 0], [0 1 0]: L2 = max(0, -1, 0) = 0, L3 = min(0, 0) = 0;
//          len 3 is odd and 0 < 3, so append 3                          -> [0 0 0 3]
//   (0,1): h 2, kids [0 0], [0 0 0 3]: L2 = 0, L3 = 0, L4 = max(0, 2) = 2;
//          len 4 even and 2 <= 2, so L4 = 2                             -> [0 0 0 2]
//   (0,0): h 1, child [0 0 0 2]: L4 = max(0, 1) = 1, then L4 = h = 1      -> [0 0 0 1]
//   (1,0), (2,0): h 0                                                   -> [0 0 0 0]
// Total variation: 2 (2,2) + 2 (1,2) + 3 (1,1) + 2 (0,1) + 1 (0,0) = 10.
TEST(MarkerLists, HandWorked3x3) {
  HeightMap h(3, 3);
  h << 1, 2, 0, 0, 3, 0, 0, 0, 2;
  const Grid g{3, 3};
  std::vector<int32_t> parent(9);
  parent[g.index(2, 0)] = S;
  parent[g.index(1, 0)] = g.index(2, 0);
  parent[g.index(0, 0)] = g.index(1, 0);
  parent[g.index(0, 1)] = g.index(0, 0);
  parent[g.index(0, 2)] = g.index(0, 1);
  parent[g.index(1, 1)] = g.index(0, 1);
  parent[g.index(2, 1)] = g.index(1, 1);
  parent[g.index(1, 2)] = g.index(1, 1);
  parent[g.index(2, 2)] = g.index(1, 2);
  const RootedTree tree(parent);
  const MarkerLists m = build_marker_lists(tree, h, {InnerLoop::Paper});
  using V = std::vector<int32_t>;
  EXPECT_EQ(list_of(m, g.index(0, 2)), (V{0, 0}));
  EXPECT_EQ(list_of(m, g.index(2, 1)), (V{0, 0}));
  EXPECT_EQ(list_of(m, g.index(2, 2)), (V{0, 2}));
  EXPECT_EQ(list_of(m, g.index(1, 2)), (V{0, 1, 0}));
  EXPECT_EQ(list_of(m, g.index(1, 1)), (V{0, 0, 0, 3}));
  EXPECT_EQ(list_of(m, g.index(0, 1)), (V{0, 0, 0, 2}));
  EXPECT_EQ(list_of(m, g.index(0, 0)), (V{0, 0, 0, 1}));
  EXPECT_EQ(list_of(m, g.index(1, 0)), (V{0, 0, 0, 0}));
  EXPECT_EQ(list_of(m, tree.root()), (V{0, 0, 0, 0}));
  EXPECT_EQ(m.total_variation(), 10);

  // Event trees, depth first, lower values first (Algorithm 5). Phase 1:
  // (2,2) = 1 rests on (1,2) = 0, so it comes before (1,2) = 1, which then
  // supports (2,2) = 2. Phase 2 takes the ramp (1,2) down. Phase 3 grows
  // from the deepest low value outwards: (1,1) = 1 rests on (0,1) = 0, ...
  std::vector<Action> actions;
  generate_actions(tree, m, actions);
  const std::vector<std::tuple<Op, int, int>> expected = {
      {Op::Add, 2, 2}, {Op::Add, 1, 2}, {Op::Add, 2, 2}, {Op::Remove, 1, 2}, {Op::Add, 1, 1},
      {Op::Add, 0, 1}, {Op::Add, 1, 1}, {Op::Add, 0, 0}, {Op::Add, 0, 1},    {Op::Add, 1, 1}};
  ASSERT_EQ(actions.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const auto [op, r, c] = expected[i];
    EXPECT_EQ(actions[i].op, op) << "action " << i;
    EXPECT_EQ(actions[i].cell, g.index(r, c)) << "action " << i;
  }

  Plan plan;
  plan.tree = "hand";
  plan.input = h;
  plan.workspace = g;
  plan.parent = parent;
  plan.actions = actions;
  const auto result = sim::check_plan(plan, {sim::PlanCheckOptions::Reachability::Always});
  EXPECT_TRUE(result.ok()) << result.message();
}

TEST(MarkerLists, LoneTowerCostsHSquaredUnderRbr) {
  for (int32_t h = 0; h <= 12; ++h) {
    HeightMap one(1, 1);
    one(0, 0) = h;
    const Plan plan = make_plan(one, {TreeKind::Rbr, {InnerLoop::Paper}});
    EXPECT_EQ(plan.operations(), int64_t{h} * h) << "h = " << h;
    EXPECT_TRUE(sim::check_plan(plan).ok());
  }
}

TEST(MarkerLists, ReservoirMarkerAboveZeroMeansTheWorkspaceIsTooSmall) {
  // A 3 in the middle of a 3x3 workspace needs a ramp of 2 on a boundary
  // cell, which no robot could climb from outside (Lemma 1 and Algorithm 1).
  HeightMap h = HeightMap::Zero(3, 3);
  h(1, 1) = 3;
  const RootedTree tree(row_by_row_tree(Grid{3, 3}, false));
  EXPECT_THROW(build_marker_lists(tree, h), std::logic_error);
}

}  // namespace
}  // namespace termes::planner
