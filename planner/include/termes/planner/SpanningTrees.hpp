#pragma once
#include <cstdint>
#include <vector>

#include "termes/core/HeightMap.hpp"
#include "termes/planner/Workspace.hpp"

namespace termes::planner {

/// An edge of G. `b == kReservoir` joins boundary cell `a` to S.
struct GraphEdge {
  int32_t a;
  int32_t b;
};

/// The edges of G in their canonical order, which is the documented MST
/// tie-break: first every S edge, by boundary cell in row-major order; then,
/// for each cell in row-major order, the edge to its right neighbour and then
/// the edge to the neighbour below.
std::vector<GraphEdge> graph_edges(const Grid& grid);

/// Row by row (Kumar'14, outer loop): each row a chain, joined to S at its
/// first cell, or at its last cell when `last` is set. Returns a parent array.
std::vector<int32_t> row_by_row_tree(const Grid& grid, bool last);
/// Column by column: the same with columns.
std::vector<int32_t> column_by_column_tree(const Grid& grid, bool last);

/// Minimum spanning tree of G with edge weight |h_u - h_v| and every S edge
/// weighing 0 (Kumar'14, outer loop). Kruskal over graph_edges() stably
/// sorted by weight, so equal weights are taken in canonical edge order.
std::vector<int32_t> minimum_spanning_tree(const Workspace& ws);

/// Reweighted MST (Kumar'14, Algorithm 7): a grid edge weighs
/// (1 + |h_u - h_v|) / (1 + u(u) + u(v)), where the usefulness u of a cell is
/// the sum of s/h over every tower of height h that casts a shadow of size
/// s = h - manhattan > 0 on it, the tower's own cell included. S edges weigh
/// 0. Weights are compared exactly as rationals; ties fall back to the
/// canonical edge order.
std::vector<int32_t> reweighted_mst(const Workspace& ws);

/// The usefulness factor u of every cell (Algorithm 7, step 1), computed
/// exactly as reweighted_mst() does and only then rounded, for tests and
/// display.
std::vector<long double> usefulness_factors(const Workspace& ws);

/// Orients an undirected set of tree edges away from S. Throws
/// std::invalid_argument if they do not span the grid as a tree.
std::vector<int32_t> orient_from_reservoir(const Grid& grid, const std::vector<GraphEdge>& edges);

}  // namespace termes::planner
