// Lower bounds: tight where the optimum is known, never above any legal plan.
#include <gtest/gtest.h>

#include "termes/core/RandomStructure.hpp"
#include "termes/planner/LowerBounds.hpp"
#include "termes/planner/Planner.hpp"

namespace termes::planner {
namespace {

TEST(LowerBounds, LoneTowerIsExactlyHSquared) {
  for (int32_t h = 0; h <= 15; ++h) {
    const LowerBounds b = lower_bounds(HeightMap::Constant(1, 1, h));
    EXPECT_EQ(b.sum_of_heights, h);
    EXPECT_EQ(b.best(), int64_t{h} * h) << "h = " << h;
  }
}

TEST(LowerBounds, SelfClimbablePyramidNeedsNoExcess) {
  HeightMap pyramid(7, 7);
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 7; ++c) pyramid(r, c) = 4 - std::max(std::abs(r - 3), std::abs(c - 3));
  const LowerBounds b = lower_bounds(pyramid);
  EXPECT_EQ(b.best(), b.sum_of_heights);
  EXPECT_EQ(make_plan(pyramid, {.tree = TreeKind::Rbr}).operations(), b.best());
}

TEST(LowerBounds, NeverAboveAnyLegalPlan) {
  SplitMix64 rng(77);
  for (int i = 0; i < 400; ++i) {
    const auto rows = static_cast<int32_t>(1 + rng.below(7));
    const auto cols = static_cast<int32_t>(1 + rng.below(7));
    const HeightMap input =
        random_structure(rows, cols, static_cast<int32_t>(1 + rng.below(12)),
                         static_cast<double>(rng.below(100)) / 100.0, rng.next());
    const LowerBounds b = lower_bounds(input);
    EXPECT_GE(b.ramp_excess, b.sum_of_heights);
    for (TreeKind k : all_tree_kinds()) {
      const Plan plan = make_plan(input, {.tree = k});
      ASSERT_LE(b.best(), plan.operations()) << tree_name(k) << " instance " << i;
      EXPECT_EQ(plan.lower_bound, b.best());
    }
  }
}

TEST(LowerBounds, IsolatedTowerInsideAStructureStillNeedsItsRamp) {
  // A 4 in a ring of 1s. Standing for the last block needs a ring cell n at
  // 3 (2 above its goal); the cheapest climb to it is along the ring, whose
  // cells must be at >= 2 and >= 1: excess 2 + 1 + 0 = 3, so the bound is
  // 12 + 2 * 3 = 18.
  HeightMap m = HeightMap::Constant(3, 3, 1);
  m(1, 1) = 4;
  const LowerBounds b = lower_bounds(m);
  EXPECT_EQ(b.sum_of_heights, 12);
  EXPECT_EQ(b.best(), 18);
  EXPECT_LE(b.best(), make_plan(m, {.tree = TreeKind::Mst}).operations());
}

}  // namespace
}  // namespace termes::planner

#include "termes/planner/ExactSolver.hpp"

namespace termes::planner {
namespace {

TEST(LowerBounds, NeverAboveTheExactOptimumOnEvery2x2WithHeightsUpTo2) {
  int tight = 0;
  for (int code = 0; code < 81; ++code) {
    HeightMap m(2, 2);
    int x = code;
    for (int k = 0; k < 4; ++k, x /= 3) m.data()[k] = x % 3;
    const ExactResult exact = solve_optimal(m);
    ASSERT_EQ(exact.status, ExactStatus::Optimal) << exact.message;
    const int64_t bound = lower_bounds(m).best();
    ASSERT_LE(bound, exact.operations) << m;
    tight += bound == exact.operations;
  }
  EXPECT_GT(tight, 40);  // measured: the bound is exact on most of these
}

}  // namespace
}  // namespace termes::planner
