#pragma once
#include <cstdint>
#include <vector>

#include "termes/core/Plan.hpp"

namespace termes::planner {

/// Reservoir trips and walking distance of a single-robot plan. A trip goes
/// out from the reservoir and back; entering or leaving the grid counts as
/// one step, as does each move between cells. The way back retraces the
/// route in; after a carried add it is the tree path from the standing cell.
struct TravelStats {
  int64_t trips = 0;
  int64_t distance = 0;
  int64_t peak_blocks = 0;  ///< most blocks out of the reservoir at once
  int64_t peak_after = 0;   ///< the action after which that peak is reached
};

TravelStats travel_stats(const Plan& plan);

/// The cells a robot walks for `action`, boundary cell first and standing
/// cell last (empty when it stands outside): the explicit route, or the tree
/// path from S to the target's parent.
std::vector<int32_t> action_route(const Plan& plan, const Action& action);

/// Block reuse (Kumar'14, Discussion): wherever a removal made standing on
/// the grid is directly followed by an addition, the robot carries the
/// removed block to its next drop-off along a shortest legal path on the
/// current heights, instead of returning it and fetching another, when that
/// walk is shorter. Marks those additions `carry`. Returns how many.
int64_t short_circuit(Plan& plan);

/// Deletes adjacent pairs that undo each other (a block added and removed
/// again on the same cell, or removed and put back), repeatedly, as in
/// bracket matching. Always legal: the state after such a pair equals the
/// state before it, so no other action sees a difference. Returns how many
/// actions were deleted. Requires a plan without carried actions.
int64_t cancel_inverse_pairs(Plan& plan);

}  // namespace termes::planner
