// Algorithm 1 (corrected): workspace sizes and offsets, worked by hand.
#include <gtest/gtest.h>

#include "support/Matrices.hpp"
#include "termes/planner/Workspace.hpp"

namespace termes::planner {
namespace {

using termes::test::matrix;

TEST(Workspace, LoneTowerIsPaddedByHeightMinusOne) {
  const Workspace ws = compute_workspace(matrix({{5}}));
  EXPECT_EQ(ws.grid.rows, 9);
  EXPECT_EQ(ws.grid.cols, 9);
  EXPECT_EQ(ws.row_offset, 4);
  EXPECT_EQ(ws.col_offset, 4);
  EXPECT_EQ(ws.target(4, 4), 5);
  EXPECT_EQ(ws.target.sum(), 5);
}

TEST(Workspace, EmptyAndLowCellsNeedNoPadding) {
  // As printed, Algorithm 1 would pad an empty cell by -1 and shrink the
  // workspace below the input; the input must always stay inside.
  const Workspace ws = compute_workspace(matrix({{0, 1}, {1, 0}}));
  EXPECT_EQ(ws.grid.rows, 2);
  EXPECT_EQ(ws.grid.cols, 2);
  EXPECT_EQ(ws.row_offset, 0);
  EXPECT_EQ(ws.col_offset, 0);
  const Workspace zero = compute_workspace(matrix({{0, 0, 0}}));
  EXPECT_EQ(zero.grid.rows, 1);
  EXPECT_EQ(zero.grid.cols, 3);
}

TEST(Workspace, PaddingFollowsTheTallestReachInEachDirection) {
  // A 3 at (0, 2) reaches 2 cells up, down and right; nothing reaches left
  // past column 0. Rows: -2..2 (5); columns: 0..4 (5).
  const Workspace ws = compute_workspace(matrix({{1, 0, 3}}));
  EXPECT_EQ(ws.grid.rows, 5);
  EXPECT_EQ(ws.grid.cols, 5);
  EXPECT_EQ(ws.row_offset, 2);
  EXPECT_EQ(ws.col_offset, 0);
  EXPECT_EQ(ws.target(2, 0), 1);
  EXPECT_EQ(ws.target(2, 2), 3);
  EXPECT_EQ(ws.target.sum(), 4);
}

TEST(Workspace, GizaNeedsNoPadding) {
  // 8 - Chebyshev distance from the centre: every tower's reach ends exactly
  // at the input's edge.
  HeightMap giza(15, 15);
  for (int r = 0; r < 15; ++r)
    for (int c = 0; c < 15; ++c) giza(r, c) = 8 - std::max(std::abs(r - 7), std::abs(c - 7));
  const Workspace ws = compute_workspace(giza);
  EXPECT_EQ(ws.grid.rows, 15);
  EXPECT_EQ(ws.grid.cols, 15);
  EXPECT_EQ(ws.row_offset, 0);
  EXPECT_EQ(ws.col_offset, 0);
}

}  // namespace
}  // namespace termes::planner
