#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "termes/core/Plan.hpp"

namespace termes::sim {

/// The rules a single-robot plan can break. Each has a stable name.
enum class PlanRule {
  Malformed,             ///< sizes or cells out of range (parse_plan rejects these first)
  ParentNotAdjacent,     ///< a parent entry is not a 4-neighbour
  ReservoirNotBoundary,  ///< a cell hangs off S but is not on the boundary
  ParentCycle,           ///< the parent array does not lead every cell to S
  RouteStartNotBoundary,
  RouteEntryTooHigh,  ///< the first cell is higher than a robot can step from the ground
  RouteStepNotAdjacent,
  RouteStepTooSteep,     ///< a step changes height by more than one block
  StandNotAdjacent,      ///< the standing cell is not next to the target
  AddHeightMismatch,     ///< adding needs the robot level with the target
  RemoveHeightMismatch,  ///< removing needs the robot one below the target
  RemoveFromGround,
  Unreachable,        ///< breadth-first search cannot reach the standing cell
  CarryWithoutBlock,  ///< a carry that does not follow a removal made standing on the grid
  CarryRouteStart,    ///< a carry route that does not start where the robot stood
  Stranded,           ///< after acting on a cell of its own route, the robot cannot get out
  FinalHeightMismatch,
};

std::string_view rule_name(PlanRule rule);

/// The first rule a plan breaks. `action` is the index of the offending
/// action, or -1 for the parent array, or the number of actions for the
/// final state.
struct PlanViolation {
  int64_t action = -1;
  PlanRule rule{};
  std::string detail;
};

/// How much checking to do. The BFS reachability check is implied by a
/// legal route, so Auto skips it on huge plans where it would cost
/// cells x actions.
struct PlanCheckOptions {
  enum class Reachability { Auto, Always, Never };
  Reachability reachability = Reachability::Auto;
  int64_t auto_budget = 300'000'000;  ///< cells x actions up to which Auto runs the BFS
};

struct PlanCheckResult {
  std::optional<PlanViolation> violation;
  bool reachability_checked = false;

  bool ok() const { return !violation.has_value(); }
  /// One line: "ok" or "action 12: add-height-mismatch: ...".
  std::string message() const;
};

/// Replays `plan` from its start state and checks every action against the
/// world rules, then the final heights against the input. Independent of
/// how the plan was made: it reads only heights, routes and the parent array
/// (which defines the implicit routes).
PlanCheckResult check_plan(const Plan& plan, const PlanCheckOptions& options = {});

}  // namespace termes::sim
