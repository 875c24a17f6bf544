#pragma once
#include "termes/core/Plan.hpp"
#include "termes/planner/Planner.hpp"

namespace termes::planner {

/// Reconfiguration from a non-empty start (Kumar'14, Discussion): plan the
/// initial and the goal structure from empty on one workspace (padded for
/// the taller of the two at every cell), run the first plan backwards to
/// take the initial structure down, then the second to build the goal. The
/// reversed plan is legal: a route never crosses its own target, so each
/// reversed step sees the same route heights with the roles of add and
/// remove exchanged. Its actions carry explicit routes, since its tree is not
/// the goal plan's. Adjacent actions that undo each other are then deleted
/// (cancel_inverse_pairs), which removes all the work where both plans
/// agree around the junction: reconfiguring a structure into itself costs 0.
/// The plan's `initial` is set; its lower bound is the sum of
/// |goal - initial| over cells. Throws InputError if the sizes differ.
Plan plan_reconfiguration(const HeightMap& initial, const HeightMap& goal,
                          const PlannerOptions& options = {});

/// The rest of a build from wherever it stands: the same reconfiguration,
/// from `current` (workspace-sized heights, e.g. the world after a robot
/// failed or the coordinator restarted) to `original`'s target, on
/// `original`'s workspace without further padding, so that the robots'
/// boundary stays where it is. Throws InputError if the sizes differ or a
/// cell is too high for a ramp to reach it inside the workspace.
Plan plan_resumption(const Plan& original, const HeightMap& current,
                     const PlannerOptions& options = {});

}  // namespace termes::planner
