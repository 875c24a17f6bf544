#pragma once
#include "termes/core/Plan.hpp"

namespace termes::planner {

/// The plan on the smallest workspace that still holds it: the input, every
/// cell a block is ever on and every cell a block is carried across, and one
/// ring of ground around them, clipped to the old workspace. Algorithm 1 pads
/// for the worst ramp a tower could need; the ramps a plan really builds are
/// usually far smaller, and since the reservoir borders every boundary cell,
/// each trip then walks less. The actions, and so the paper's objective, do
/// not change. The cut-off cells were bare ground all along, so a walk that
/// crossed them now starts where it first steps onto the new workspace, at a
/// height of at most 1, and a cell whose tree parent was cut off becomes a
/// child of S. The catch: plan_resumption() needs room for a ramp around every
/// tower, which a trimmed workspace may lack for some states; it then tries
/// other trees. Throws std::invalid_argument if `plan.parent` does not have
/// one entry per workspace cell.
Plan trim_workspace(const Plan& plan);

}  // namespace termes::planner
