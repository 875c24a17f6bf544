// The outer loop's trees: shapes, MST optimality, documented tie-breaks,
// and the exact usefulness factors of Algorithm 7.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "termes/core/RandomStructure.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/RootedTree.hpp"
#include "termes/planner/SpanningTrees.hpp"

namespace termes::planner {
namespace {

constexpr int32_t S = kReservoir;

TEST(SpanningTrees, RowByRowChainsEachRowFromItsFirstOrLastCell) {
  const Grid g{2, 3};
  EXPECT_EQ(row_by_row_tree(g, false), (std::vector<int32_t>{S, 0, 1, S, 3, 4}));
  EXPECT_EQ(row_by_row_tree(g, true), (std::vector<int32_t>{1, 2, S, 4, 5, S}));
}

TEST(SpanningTrees, ColumnByColumnChainsEachColumn) {
  const Grid g{2, 3};
  EXPECT_EQ(column_by_column_tree(g, false), (std::vector<int32_t>{S, S, S, 0, 1, 2}));
  EXPECT_EQ(column_by_column_tree(g, true), (std::vector<int32_t>{3, 4, 5, S, S, S}));
}

TEST(SpanningTrees, GraphEdgesAreInCanonicalOrder) {
  const auto edges = graph_edges(Grid{2, 2});
  // Four S edges (every cell is on the boundary), then right/down per cell.
  ASSERT_EQ(edges.size(), 8u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(edges[i].b, S);
  EXPECT_EQ(edges[4].a, 0);
  EXPECT_EQ(edges[4].b, 1);
  EXPECT_EQ(edges[5].a, 0);
  EXPECT_EQ(edges[5].b, 2);
  EXPECT_EQ(edges[6].a, 1);
  EXPECT_EQ(edges[6].b, 3);
  EXPECT_EQ(edges[7].a, 2);
  EXPECT_EQ(edges[7].b, 3);
}

TEST(SpanningTrees, MstTieBreakTakesTheFirstEdgeInCanonicalOrder) {
  // A flat 3x3 of ones: the workspace is the input; every boundary cell hangs
  // off S (weight 0, first); the centre's four edges all weigh 0, and the
  // first in canonical order is the down edge of (0, 1).
  HeightMap flat = HeightMap::Constant(3, 3, 1);
  const Workspace ws = compute_workspace(flat);
  const auto parent = minimum_spanning_tree(ws);
  for (int32_t c = 0; c < 9; ++c) {
    if (c != 4) {
      EXPECT_EQ(parent[c], S) << c;
    }
  }
  EXPECT_EQ(parent[4], 1);
}

// Prim's algorithm on G with the same weights, to confirm Kruskal's total.
int64_t prim_weight(const Workspace& ws) {
  const Grid& g = ws.grid;
  const int32_t n = g.cells();
  std::vector<int64_t> best(static_cast<size_t>(n), std::numeric_limits<int64_t>::max());
  std::vector<bool> in(static_cast<size_t>(n), false);
  for (int32_t c = 0; c < n; ++c)
    if (g.is_boundary(c)) best[c] = 0;
  int64_t total = 0;
  for (int32_t it = 0; it < n; ++it) {
    int32_t u = -1;
    for (int32_t c = 0; c < n; ++c)
      if (!in[c] && (u < 0 || best[c] < best[u])) u = c;
    in[u] = true;
    total += best[u];
    int32_t nb[4];
    const int k = g.neighbours(u, nb);
    for (int i = 0; i < k; ++i)
      best[nb[i]] = std::min<int64_t>(best[nb[i]], std::abs(ws.height(u) - ws.height(nb[i])));
  }
  return total;
}

int64_t tree_weight(const Workspace& ws, const std::vector<int32_t>& parent) {
  int64_t total = 0;
  for (int32_t c = 0; c < ws.cells(); ++c)
    if (parent[c] != S) total += std::abs(ws.height(c) - ws.height(parent[c]));
  return total;
}

TEST(SpanningTrees, MstHasMinimumWeightAndIsATreeOfGridNeighbours) {
  for (uint64_t seed = 0; seed < 60; ++seed) {
    const HeightMap input = random_structure(1 + static_cast<int32_t>(seed % 6),
                                             1 + static_cast<int32_t>(seed % 5), 6, 0.3, seed);
    const Workspace ws = compute_workspace(input);
    const auto parent = minimum_spanning_tree(ws);
    const RootedTree tree(parent);  // throws on a cycle
    for (int32_t c = 0; c < ws.cells(); ++c) {
      if (parent[c] == S)
        EXPECT_TRUE(ws.grid.is_boundary(c));
      else
        EXPECT_TRUE(ws.grid.adjacent(c, parent[c]));
    }
    EXPECT_EQ(tree_weight(ws, parent), prim_weight(ws)) << "seed " << seed;
    EXPECT_EQ(parent, minimum_spanning_tree(ws)) << "deterministic";
  }
}

TEST(SpanningTrees, UsefulnessOfALoneTowerIsItsRelativeShadow) {
  HeightMap one(1, 1);
  one(0, 0) = 3;
  const Workspace ws = compute_workspace(one);  // 5x5, tower at (2, 2)
  const auto u = usefulness_factors(ws);
  auto at = [&](int r, int c) {
    return static_cast<double>(u[static_cast<size_t>(ws.grid.index(r, c))]);
  };
  EXPECT_DOUBLE_EQ(at(2, 2), 1.0);        // own cell: s = h
  EXPECT_DOUBLE_EQ(at(1, 2), 2.0 / 3.0);  // distance 1
  EXPECT_DOUBLE_EQ(at(2, 0), 1.0 / 3.0);  // distance 2
  EXPECT_DOUBLE_EQ(at(1, 1), 1.0 / 3.0);  // manhattan 2
  EXPECT_DOUBLE_EQ(at(0, 1), 0.0);        // manhattan 3: no shadow
  EXPECT_DOUBLE_EQ(at(0, 0), 0.0);
}

TEST(SpanningTrees, UsefulnessSumsOverTowers) {
  HeightMap two(1, 3);
  two << 2, 0, 2;
  const Workspace ws = compute_workspace(two);  // 3x5, towers at (1,1) and (1,3)
  const auto u = usefulness_factors(ws);
  auto at = [&](int r, int c) {
    return static_cast<double>(u[static_cast<size_t>(ws.grid.index(r, c))]);
  };
  EXPECT_DOUBLE_EQ(at(1, 2), 1.0);  // half a shadow from each tower
  EXPECT_DOUBLE_EQ(at(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(at(0, 2), 0.0);
}

// rmst weight of an edge, in long double (for a tolerance comparison only).
long double rmst_weight(const Workspace& ws, const std::vector<long double>& u, int32_t a,
                        int32_t b) {
  return (1.0L + std::abs(ws.height(a) - ws.height(b))) / (1.0L + u[a] + u[b]);
}

TEST(SpanningTrees, RmstMinimisesTheReweightedTotal) {
  for (uint64_t seed = 0; seed < 30; ++seed) {
    const HeightMap input = random_structure(6, 6, 10, 0.5, seed + 100);
    const Workspace ws = compute_workspace(input);
    const auto u = usefulness_factors(ws);
    auto total = [&](const std::vector<int32_t>& parent) {
      long double t = 0;
      for (int32_t c = 0; c < ws.cells(); ++c)
        if (parent[c] != S) t += rmst_weight(ws, u, c, parent[c]);
      return t;
    };
    const auto rmst = reweighted_mst(ws);
    const RootedTree tree(rmst);
    const long double best = total(rmst);
    for (TreeKind k : {TreeKind::Rbr, TreeKind::Cbc, TreeKind::Mst, TreeKind::RbrLast})
      EXPECT_LE(best, total(build_tree(ws, k)) + 1e-9L) << tree_name(k) << " seed " << seed;
    EXPECT_EQ(rmst, reweighted_mst(ws)) << "deterministic";
  }
}

TEST(SpanningTrees, RmstHandlesHeightsWhoseLcmOverflows128Bits) {
  // Distinct heights 1..60 make lcm(1..60) ~ 9.7e24, past the int128 path;
  // the arbitrary-precision fallback must give a valid spanning tree.
  HeightMap input = HeightMap::Zero(1, 60);
  for (int c = 0; c < 60; ++c) input(0, c) = 60 - c;
  const Workspace ws = compute_workspace(input);
  const auto parent = reweighted_mst(ws);
  EXPECT_NO_THROW(RootedTree{parent});
  const Plan plan = plan_on_tree(ws, parent, "rmst");
  EXPECT_GE(plan.operations(), sum_of_heights(input));
}

}  // namespace
}  // namespace termes::planner
