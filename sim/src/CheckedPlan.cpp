#include "termes/sim/CheckedPlan.hpp"

#include <stdexcept>

#include "termes/core/InputError.hpp"
#include "termes/core/PlanFile.hpp"
#include "termes/planner/TrimmedWorkspace.hpp"
#include "termes/sim/PlanChecker.hpp"

namespace termes::sim {

Plan read_checked_plan(const std::string& path, bool trim) {
  Plan plan = read_plan(path);
  const auto verdict = check_plan(plan);
  if (!verdict.ok()) throw InputError(path, "the plan is illegal: " + verdict.message());
  if (!trim) return plan;
  plan = planner::trim_workspace(plan);
  const auto trimmed = check_plan(plan);
  if (!trimmed.ok()) throw std::logic_error("the trimmed plan is illegal: " + trimmed.message());
  return plan;
}

Plan make_checked_plan(const HeightMap& structure, const planner::PlannerOptions& options) {
  Plan plan = planner::make_plan(structure, options);
  const auto verdict = check_plan(plan);
  if (!verdict.ok())
    throw std::logic_error("the " + plan.tree + " plan is illegal: " + verdict.message());
  return plan;
}

void require_team_plan(const Plan& plan, const std::string& source) {
  for (const Action& a : plan.actions)
    if (a.carry) throw InputError(source, "plans with carried blocks (--reuse) are single-robot");
}

}  // namespace termes::sim
