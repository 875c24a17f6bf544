#pragma once
#include <cstdint>
#include <optional>

#include "termes/core/HeightMap.hpp"
#include "termes/core/Schedule.hpp"

namespace termes::robot_agent {

/// How long each physical step of a TERMES robot takes, in seconds. The
/// defaults are the TERMES robots' figures (issue 5).
struct ActionTimes {
  double move = 7.6;         ///< one cell forward on the level
  double climb_up = 19.0;    ///< one cell forward and one block up
  double climb_down = 10.9;  ///< one cell forward and one block down
  double turn = 6.4;         ///< a quarter turn on the spot
  double pick_up = 5.6;      ///< take the block in front (or from the reservoir)
  double place = 21.6;       ///< put the carried block down in front
};

/// Where a robot faces. North is row - 1, east is column + 1.
enum class Heading : uint8_t { North, East, South, West };

/// A robot's pose as the timing model sees it.
struct Pose {
  int32_t cell = -1;  ///< -1 = off-grid
  Heading heading = Heading::North;
};

/// The time one action takes, and the pose it leaves the robot in.
struct TimedAction {
  double seconds = 0;
  Pose after;
};

/// The time `action` (nullopt = wait) on `cell` takes a robot at `pose`,
/// where `from_height` is the height of the robot's cell (0 off-grid) and
/// `to_height` that of `cell`, both at the start of the tick. A move, enter
/// or exit first turns to face its way (a quarter turn each, a half turn
/// two), then steps, climbs up or climbs down; a place or remove turns to
/// face the cell, then places or picks up. Entering with a block picks it
/// up at the reservoir first; a robot entering faces into the grid. Off
/// the grid, a place picks a block up at the reservoir and places it, and a
/// remove picks up. The coordinator uses the same model to report a
/// build's makespan in seconds.
TimedAction time_action(const ActionTimes& times, const Grid& grid, const Pose& pose,
                        const std::optional<RobotAction>& action, int32_t cell, bool carry,
                        int32_t from_height, int32_t to_height);

}  // namespace termes::robot_agent
