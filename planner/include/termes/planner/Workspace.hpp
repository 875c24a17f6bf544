#pragma once
#include <cstdint>

#include "termes/core/HeightMap.hpp"

namespace termes::planner {

/// The frame of reference the planner builds in: the input matrix plus enough
/// empty border for every ramp it could need (Kumar'14, Algorithm 1).
struct Workspace {
  Grid grid;
  int32_t row_offset = 0;  ///< input (i, j) is workspace (i + row_offset, j + col_offset)
  int32_t col_offset = 0;
  HeightMap input;   ///< the user's structure
  HeightMap target;  ///< the input embedded in the workspace

  int32_t cells() const { return grid.cells(); }
  int32_t height(int32_t cell) const { return target.data()[cell]; }
};

/// Algorithm 1, corrected. As printed, an empty cell gets a padding of -1 and
/// can index outside the workspace; here a tower of height h is padded by
/// max(h-1, 0) cells on every side (Chebyshev distance, so the workspace stays
/// rectangular), and the whole input matrix always stays inside. h-1 is
/// enough: a tower's influence on any marker list decays by one per step
/// (Lemma 1), so a boundary cell never needs a marker above 1 and the robot
/// can always step onto it from the ground. Throws InputError past
/// limits::kMaxWorkspaceCells.
Workspace compute_workspace(const HeightMap& input);

}  // namespace termes::planner
