#pragma once
#include <cstdint>

#include "termes/core/HeightMap.hpp"

namespace termes::planner {

/// Lower bounds on the operations any plan needs, whatever its tree.
struct LowerBounds {
  int64_t sum_of_heights = 0;  ///< every goal block is added at least once
  int64_t ramp_excess = 0;     ///< sum of heights + 2 x the forced temporary blocks (see below)

  int64_t best() const { return ramp_excess > sum_of_heights ? ramp_excess : sum_of_heights; }
};

/// The ramp-excess bound. Take any tower t of height H >= 2 and the moment its
/// last block goes on: t stands at H-1 and the robot stands at H-1 on a
/// neighbour n, having walked from outside. Loop-erase that walk into a
/// simple path P = (c_0, ..., c_m = n); its steps are steps of the walk, so
/// consecutive heights differ by at most one, and the height of c_j is at
/// least H-1-(m-j); c_0 is a boundary cell the robot entered, so it is at
/// most 1. At that moment a cell c of P holds at least max(0, a - h(c))
/// blocks above its goal height h(c), where a is that least height; P is
/// simple, so these excess blocks are distinct, and each must later be
/// removed. With adds - removes = sum of h, ops = sum of h + 2 removes >=
/// sum of h + 2 E(t), E(t) the least such excess over all paths. If P passes
/// through t (at height exactly H-1) the part after t can only add excess,
/// so the best such path ends ..., m, t, n and its cells before t are
/// constrained from t; otherwise P avoids t. E(t) is computed exactly for
/// this relaxation by a layered dynamic program over (cell, steps-to-n) in
/// a window of radius H around t, outside which every constraint is void.
/// The bound takes the worst tower, tallest first, while the work stays
/// within `work_budget` cell-steps. A lone tower of height h gets exactly
/// h^2, its optimum.
LowerBounds lower_bounds(const HeightMap& input, int64_t work_budget = 20'000'000);

}  // namespace termes::planner
