// The contract every tree strategy must meet, on a shared set of random
// instances: legal plans whose operation count is the marker lists' total
// variation, cell by cell.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "termes/core/RandomStructure.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/planner/MarkerLists.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/RootedTree.hpp"
#include "termes/sim/PlanChecker.hpp"

namespace termes::planner {
namespace {

struct Instance {
  uint64_t seed;
  HeightMap input;
};

// Sizes 1..12, heights 0..15, fill from empty to full.
std::vector<Instance> random_instances(int count) {
  std::vector<Instance> out;
  SplitMix64 rng(2024);
  for (int i = 0; i < count; ++i) {
    const auto rows = static_cast<int32_t>(1 + rng.below(12));
    const auto cols = static_cast<int32_t>(1 + rng.below(12));
    const auto max_h = static_cast<int32_t>(1 + rng.below(15));
    const double empty = static_cast<double>(rng.below(101)) / 100.0;
    const uint64_t seed = rng.next();
    out.push_back({seed, random_structure(rows, cols, max_h, empty, seed)});
  }
  return out;
}

class EveryTree : public ::testing::TestWithParam<TreeKind> {};

TEST_P(EveryTree, ThousandRandomInstancesGiveLegalPlansMatchingTheTotalVariation) {
  const TreeKind kind = GetParam();
  const auto instances = random_instances(1000);
  int index = 0;
  for (const Instance& inst : instances) {
    const Plan plan = make_plan(inst.input, {.tree = kind});
    // The BFS reachability check costs cells x actions; run it on every
    // 25th instance, the (sufficient) route checks on all.
    sim::PlanCheckOptions options;
    options.reachability = index++ % 25 == 0 ? sim::PlanCheckOptions::Reachability::Always
                                             : sim::PlanCheckOptions::Reachability::Never;
    const auto result = sim::check_plan(plan, options);
    ASSERT_TRUE(result.ok()) << tree_name(kind) << " seed " << inst.seed << ": "
                             << result.message();
    EXPECT_GE(plan.operations(), sum_of_heights(inst.input));

    // Count operations per cell and compare with the marker lists.
    std::vector<int64_t> per_cell(static_cast<size_t>(plan.workspace.cells()), 0);
    for (const Action& a : plan.actions) ++per_cell[a.cell];
    if (kind == TreeKind::Tbt) {
      // Each tower's own chain: h adds on the tower, 2(h-d) on ramp cell d.
      int64_t squares = 0;
      for (Eigen::Index k = 0; k < inst.input.size(); ++k)
        squares += int64_t{inst.input.data()[k]} * inst.input.data()[k];
      EXPECT_EQ(plan.operations(), squares);
      for (const Action& a : plan.actions) ASSERT_TRUE(a.has_route());
      continue;
    }
    const Workspace ws = compute_workspace(inst.input);
    const RootedTree tree(build_tree(ws, kind));
    const MarkerLists lists = build_marker_lists(tree, ws.target, PlannerOptions{}.inner);
    ASSERT_EQ(plan.operations(), lists.total_variation()) << "seed " << inst.seed;
    for (int32_t c = 0; c < ws.cells(); ++c) {
      const auto l = lists.of(c);
      int64_t tv = 0;
      for (size_t i = 1; i < l.size(); ++i) tv += std::abs(l[i] - l[i - 1]);
      ASSERT_EQ(per_cell[c], tv) << "cell " << c << " seed " << inst.seed;
    }
    // Routes are implicit: the tree path from S to the target's parent.
    for (const Action& a : plan.actions) ASSERT_FALSE(a.has_route());
    EXPECT_EQ(plan.parent, tree.parent());
  }
}

TEST_P(EveryTree, SelfClimbableStructuresNeedNoRamps) {
  // Every tree builds the Giza pyramid at exactly its sum of heights under
  // rbr, mst and rmst (the paper's Table 2); check the shipped file.
  const TreeKind kind = GetParam();
  const HeightMap giza = read_structure(std::filesystem::path(TERMES_DATA_DIR) / "giza.txt");
  EXPECT_EQ(sum_of_heights(giza), 680);
  const Plan plan = make_plan(giza, {.tree = kind});
  EXPECT_TRUE(sim::check_plan(plan).ok());
  if (kind == TreeKind::Rbr || kind == TreeKind::Mst || kind == TreeKind::Rmst) {
    EXPECT_EQ(plan.operations(), 680);
  }
  if (kind == TreeKind::Tbt) {
    EXPECT_EQ(plan.operations(), 2752);  // the paper's TBT figure: sum of h^2
  }
}

INSTANTIATE_TEST_SUITE_P(Trees, EveryTree,
                         ::testing::ValuesIn(all_tree_kinds().begin(), all_tree_kinds().end()),
                         [](const auto& param_info) {
                           std::string name(tree_name(param_info.param));
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(KnownOptima, SmallShapes) {
  // The best tree meets the known optimum on these (issue: 2x2x3 = 18,
  // 3x3x3 = 33, a lone tower = h^2).
  auto best = [](const HeightMap& m) {
    int64_t b = INT64_MAX;
    for (TreeKind k : all_tree_kinds()) b = std::min(b, make_plan(m, {.tree = k}).operations());
    return b;
  };
  EXPECT_EQ(best(HeightMap::Constant(2, 2, 3)), 18);
  EXPECT_EQ(best(HeightMap::Constant(3, 3, 3)), 33);
  EXPECT_EQ(best(HeightMap::Constant(1, 1, 7)), 49);
}

}  // namespace
}  // namespace termes::planner
