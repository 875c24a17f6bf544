#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "termes/core/Schedule.hpp"

namespace termes::sim {

/// The rules a multi-robot schedule can break. Each has a stable kebab-case
/// name (rule_name) that tools and tests match on.
enum class ScheduleRule {
  Malformed,         ///< bad ids, cells, order or sizes (parse_schedule rejects these first)
  EnterOnGrid,       ///< enter by a robot that is already on the grid
  EnterNotBoundary,  ///< enter onto an interior cell
  EnterTooHigh,      ///< enter onto a boundary cell higher than one block
  ExitOffGrid,       ///< exit by a robot that is not on the grid
  ExitNotBoundary,   ///< exit from an interior cell
  ExitTooHigh,       ///< exit from a boundary cell higher than one block
  MoveOffGrid,       ///< move by a robot that is not on the grid
  MoveNotAdjacent,   ///< move to a cell that is not a 4-neighbour
  MoveTooSteep,      ///< move that climbs or drops more than one block
  PlaceWithoutBlock,
  PlaceNotAdjacent,
  PlaceHeightMismatch,  ///< placing needs the target level with the robot's cell
  RemoveWhileCarrying,
  RemoveNotAdjacent,
  RemoveHeightMismatch,        ///< removing needs the target one above the robot's cell
  ReservoirPlaceNotBoundary,   ///< an off-grid robot places onto an interior cell
  ReservoirPlaceHeight,        ///< ... or onto a boundary cell that is not at height 0
  ReservoirRemoveNotBoundary,  ///< an off-grid robot removes from an interior cell
  ReservoirRemoveHeight,       ///< ... or from a boundary cell that is not at height 1
  Collision,                   ///< two robots on one cell at the end of a tick
  Swap,                        ///< two robots trade cells in one tick
  OpOnOccupiedCell,  ///< a placed or removed cell is occupied at the start or end of the tick
  SimultaneousOp,    ///< two robots change one cell in one tick
  RobotLeftOnGrid,   ///< a robot is still on the grid at the end
  FinalHeightMismatch,
  MakespanMismatch,  ///< the claimed makespan is not one past the last event's tick
};

/// The rule's stable kebab-case name, e.g. "move-too-steep".
std::string_view rule_name(ScheduleRule rule);

/// The first rule a schedule breaks. `tick` is the offending tick (the
/// actual end of the schedule for end-state rules; -1 for sizes); `robot` is
/// the robot to blame, or -1 when no robot is (final heights, sizes).
struct ScheduleViolation {
  int64_t tick = -1;
  int32_t robot = -1;
  ScheduleRule rule{};
  std::string detail;
};

/// The verdict on a schedule, with what it costs. `makespan` is one past the
/// last event's tick, `operations` the number of place and remove events.
struct ScheduleCheckResult {
  std::optional<ScheduleViolation> violation;
  int64_t makespan = 0;
  int64_t operations = 0;

  bool ok() const { return !violation.has_value(); }
  /// One line: "ok" or "tick 3 robot 1: collision: ...".
  std::string message() const;
};

/// Replays `schedule` tick by tick from its start heights and checks every
/// event against the world rules and the other robots, then the end state.
/// Independent of how the schedule was made. Within a tick, every action is
/// judged against the state at the start of the tick; the first violation
/// reported is the earliest tick's, and within a tick, actions illegal on
/// their own come before conflicts between robots, each in robot order.
/// Costs O(events + cells + robots) time: ticks without events are free.
ScheduleCheckResult check_schedule(const Schedule& schedule);

}  // namespace termes::sim
