#pragma once
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "termes/core/HeightMap.hpp"

namespace termes {

/// What one robot does in one tick of a multi-robot schedule. A tick with no
/// event for a robot is a wait.
enum class RobotAction : int8_t { Enter, Move, Place, Remove, Exit };

/// A block action: a place or a remove.
constexpr bool is_block_action(RobotAction a) {
  return a == RobotAction::Place || a == RobotAction::Remove;
}

/// The action's name in `termes-schedule/1` files: "enter", "move", "place",
/// "remove" or "exit".
std::string_view action_name(RobotAction action);
/// The action named `name` (as action_name() spells it), or nullopt.
std::optional<RobotAction> parse_action_name(std::string_view name);

/// One line of a `termes-schedule/1` file: at tick `tick`, robot `robot`
/// does `action`. `cell` is the workspace cell entered, moved to, placed on
/// or removed from (-1 for Exit); `carry` says whether an Enter brings a
/// block from the reservoir.
struct ScheduleEvent {
  int64_t tick = 0;
  int32_t robot = 0;
  RobotAction action = RobotAction::Move;
  int32_t cell = -1;
  bool carry = false;
};

/// A multi-robot schedule: the contents of a `termes-schedule/1` file.
/// Events are sorted by (tick, robot), at most one per robot per tick.
struct Schedule {
  Grid workspace;
  std::optional<HeightMap> initial;  ///< start heights; all zeros if absent
  HeightMap target;                  ///< the heights the schedule must end with
  int32_t robots = 0;
  int64_t makespan = 0;  ///< ticks until the target stands and every robot is off-grid
  std::vector<ScheduleEvent> events;

  HeightMap start() const {
    return initial ? *initial : HeightMap::Zero(workspace.rows, workspace.cols);
  }
  /// Block operations: place and remove events.
  int64_t operations() const;
};

}  // namespace termes
