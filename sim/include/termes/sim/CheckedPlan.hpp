#pragma once
#include <string>

#include "termes/core/Plan.hpp"
#include "termes/planner/Planner.hpp"

namespace termes::sim {

/// A plan file, read and judged by the plan checker: an illegal plan is the
/// user's error (InputError naming the file). With `trim`, moved to its
/// trimmed workspace (planner::trim_workspace) and judged again: an illegal
/// result there is ours (std::logic_error). The command line and the
/// coordinator node both load plan files through this.
Plan read_checked_plan(const std::string& path, bool trim = false);

/// The plan of `structure` under `options` (planner::make_plan), judged by
/// the plan checker: an illegal one is a bug of ours (std::logic_error
/// naming the tree). Every command that plans a structure to run it goes
/// through this.
Plan make_checked_plan(const HeightMap& structure, const planner::PlannerOptions& options);

/// Refuses, as the user's error naming `source`, a plan that carries
/// blocks from one action to the next (--reuse): the task graph gives every
/// action a trip of its own, so such plans are single-robot.
void require_team_plan(const Plan& plan, const std::string& source);

}  // namespace termes::sim
