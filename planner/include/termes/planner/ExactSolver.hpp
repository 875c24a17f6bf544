#pragma once
#include <cstdint>
#include <string>

#include "termes/core/HeightMap.hpp"
#include "termes/core/Plan.hpp"

namespace termes::planner {

/// Options of the exact solver; defaults are defined here once.
struct ExactOptions {
  int32_t max_input_cells = 9;  ///< input at most ~3x3
  int32_t max_height = 3;       ///< tallest tower allowed
  int64_t max_expansions = 5'000'000;
  double time_limit_seconds = 30.0;
};

enum class ExactStatus { Optimal, TooLarge, OutOfBudget };

struct ExactResult {
  ExactStatus status = ExactStatus::OutOfBudget;
  int64_t operations = -1;  ///< the optimum when status == Optimal
  Plan plan;                ///< an optimal plan (explicit routes) when Optimal
  int64_t expanded = 0;     ///< states expanded
  /// One line, e.g. "optimal: 9 operations (1234 states expanded)", or why
  /// the solver gave up.
  std::string message;
};

/// The fewest block operations a single robot needs to build `input`, by A*
/// over height maps of compute_workspace(input), from all zeros to the
/// target. For measuring the tree planners on tiny instances only: the state
/// space grows as (H+1)^cells.
///
/// Moves (each costs 1; "reachable" = breadth-first search from boundary
/// cells of height <= 1 in steps of at most one block):
///   - add on c when a reachable 4-neighbour n has h(n) == h(c), or c is a
///     boundary cell with h(c) == 0 (the robot stands outside);
///   - remove from c when h(c) >= 1 and a reachable neighbour n has
///     h(n) == h(c) - 1, or c is a boundary cell with h(c) == 1;
///   - in both cases the robot must be able to walk out again from n once c
///     has changed: it fetches every block from the reservoir and ends off
///     the grid (the checker's `stranded` rule). Without this, [[0,1],[2,3]]
///     would "cost" 6 with the robot stuck on top; with it, 8.
///
/// Assumption (made, not proved): no cell ever exceeds H, the tallest target
/// height, i.e. a robot never needs to stand above H - 1, the height it
/// places the tallest tower's top block from. Likewise ramps stay inside the
/// workspace of Algorithm 1. "Optimal" means optimal over that state space.
///
/// Heuristic (admissible and consistent; proofs in ExactSolver.cpp), with
/// base = sum_c |h(c) - t(c)| and every cell's interval [min(h, t), max(h, t)]
/// (the heights it passes through anyway), the larger of
///   - base + 2 * max over unfinished cells c of the blocks that the standing
///     spot for c's last operation, and the climb up to it, still need
///     outside those intervals;
///   - for every level k >= 2 and S = the cells with target >= k (or one
///     4-connected component of them): base + 2 * the least such extra over
///     the states just before the move that last brings S up to k, i.e. the
///     ramp that the last block on S needs (evaluated lazily, when a state is
///     first popped).
/// On the empty workspace it is exact for a lone tower (h^2), the 2x2x3
/// column (18) and the 3x3x3 cube (33). States that are mirror images of
/// each other under a symmetry of the workspace fixing the target are
/// searched once.
///
/// Gives up with TooLarge when the input has more than max_input_cells cells
/// or a height above max_height (or, whatever the options, its workspace has
/// more than 256 cells), and with OutOfBudget when max_expansions states have
/// been expanded or time_limit_seconds have passed; throws InputError on a
/// negative height. Ties are
/// broken deterministically (smaller f, then larger g, then the state first
/// generated), so the same input always gives the same plan.
///
/// The plan: tree "optimal", the workspace of compute_workspace(), a parent
/// array of row chains (each row hangs off S at its first cell), lower_bound
/// = sum of heights, and every action with an explicit route: a shortest
/// path on the heights before the action from a boundary cell of height
/// <= 1 to the standing cell, or empty when the robot stands outside.
ExactResult solve_optimal(const HeightMap& input, const ExactOptions& options = {});

}  // namespace termes::planner
