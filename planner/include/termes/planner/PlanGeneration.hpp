#pragma once
#include <vector>

#include "termes/core/Plan.hpp"
#include "termes/planner/MarkerLists.hpp"
#include "termes/planner/RootedTree.hpp"

namespace termes::planner {

/// Algorithms 4-6 of Kumar'14: walks the positive and negative event trees
/// depth-first and appends one action per block added or removed. Routes are
/// implicit: each action's robot walks the tree path from S to the target's
/// parent, where the supporting node guarantees the right height (Lemmas 2-5).
void generate_actions(const RootedTree& tree, const MarkerLists& lists, std::vector<Action>& out);

}  // namespace termes::planner
