#pragma once
#include <string>

#include "termes/core/Plan.hpp"

namespace termes::sim {

/// A plan file, read and judged by the plan checker: an illegal plan is the
/// user's error (InputError naming the file). With `trim`, moved to its
/// trimmed workspace (planner::trim_workspace) and judged again: an illegal
/// result there is ours (std::logic_error). The command line and the
/// coordinator node both load plan files through this.
Plan read_checked_plan(const std::string& path, bool trim = false);

}  // namespace termes::sim
