#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "termes/core/HeightMap.hpp"
#include "termes/core/Schedule.hpp"

/// The fleet's messages as plain termes values: what the DDS nodes hand to
/// and take from the middleware-free coordinator. Cells are linear workspace
/// indices (Grid), as everywhere in termes; only the wire spells them as
/// (row, col). Nothing here includes Fast DDS or the generated types.
namespace termes::dds {

/// A robot's own view of its health.
enum class RobotHealth : uint8_t { Ok, Degraded, Failed };

/// What a robot reports about itself (topic rt/termes/robot_state).
struct RobotStatus {
  int32_t robot = 0;
  uint64_t sequence = 0;  ///< the last assignment it executed; 0 = none yet
  int32_t cell = -1;      ///< where it stands; -1 = off-grid, at the reservoir
  int32_t height = 0;     ///< the height of that cell; 0 off-grid
  bool carrying = false;
  RobotHealth health = RobotHealth::Ok;
  int64_t stamp_ns = 0;  ///< the sender's clock, nanoseconds since the epoch
  /// The assignment it has received and not finished yet (its
  /// acknowledgement of it); 0 = none. Either 0 or above `sequence`.
  uint64_t executing = 0;

  bool on_grid() const { return cell >= 0; }
};

/// What a robot's state says of its assignment `sequence`, which the
/// coordinator has published and not had a result for.
enum class Acknowledgement : uint8_t {
  None,      ///< not received yet (or not said yet): it may have been lost
  Received,  ///< it is executing it, or has executed it (the result is on its way)
  Stale,     ///< it says it is executing an earlier assignment
  Unknown,   ///< it says it is executing a later one, which was never sent
};
inline Acknowledgement acknowledgement(const RobotStatus& status, uint64_t sequence) {
  if (status.sequence >= sequence || status.executing == sequence) return Acknowledgement::Received;
  if (status.executing == 0) return Acknowledgement::None;
  return status.executing < sequence ? Acknowledgement::Stale : Acknowledgement::Unknown;
}

/// One action handed to one robot (topic rt/termes/assignment): a schedule
/// event with a per-robot sequence number, or a wait.
struct Assignment {
  int32_t robot = 0;
  uint64_t sequence = 1;              ///< strictly increasing per robot, from 1
  int64_t tick = 0;                   ///< the tick the action is scheduled for
  std::optional<RobotAction> action;  ///< nullopt: wait where it is until `tick`
  int32_t cell =
      -1;  ///< the cell entered, moved to, placed on or removed from; -1 for exit and wait
  bool carry = false;  ///< an enter brings a block from the reservoir
  /// Robots that act in this tick, this one included (1..kMaxRobots): the
  /// world settles the tick once it has heard from them all.
  int32_t tick_robots = 1;

  /// The coordinator's event `e` as the robot's assignment number `sequence`.
  static Assignment of(const ScheduleEvent& e, uint64_t sequence, int32_t tick_robots = 1) {
    return {e.robot, sequence, e.tick, e.action, e.cell, e.carry, tick_robots};
  }
};

/// How an assignment ended.
enum class ActionStatus : uint8_t { Done, Failed };

/// What became of one assignment (topic rt/termes/action_result).
struct ActionResult {
  int32_t robot = 0;
  uint64_t sequence = 1;  ///< of the assignment it answers
  ActionStatus status = ActionStatus::Done;
  std::optional<RobotAction> action;  ///< as assigned; nullopt = wait
  int32_t cell = -1;                  ///< as assigned
};

/// One block placed (+1) or removed (-1) by a robot.
struct WorldChange {
  int32_t robot = 0;
  int32_t cell = 0;
  int32_t delta = 1;
};

/// One robot as the world knows it.
struct WorldRobot {
  int32_t robot = 0;
  int32_t cell = -1;  ///< -1 = off-grid
  bool carrying = false;
  uint64_t sequence = 0;  ///< the last assignment of it the world settled; 0 = none

  bool operator==(const WorldRobot&) const = default;
};

/// The world as it stands (topic rt/termes/world_state).
struct WorldSnapshot {
  int32_t world = 0;
  uint64_t version = 0;  ///< one more per block placed or removed; 0 = the start
  HeightMap heights;
  std::optional<WorldChange> last_change;  ///< absent at version 0
  int64_t tick = 0;                        ///< the next tick the world expects to settle
  uint64_t rejected = 0;                   ///< ticks refused because an action in them broke a rule
  int32_t pending = 0;                     ///< assignments seen for `tick` that are not settled yet
  std::vector<WorldRobot> robots;          ///< by robot id, each once
  /// Blocks placed or removed per cell since version 0, row-major; empty
  /// if not counted.
  std::vector<uint32_t> changes;
};

/// How far a coordinator has got (topic rt/termes/build_progress).
struct BuildProgress {
  int32_t coordinator = 0;
  int64_t operations_done = 0;
  int64_t operations_total = 0;
  int64_t tick = 0;
  int32_t robots_active = 0;
  int64_t reassignments = 0;
  bool finished = false;
};

/// A coordinator that is there (topic rt/termes/coordinator_presence).
struct CoordinatorPresence {
  uint64_t instance = 1;   ///< random, once per process; never 0
  int64_t started_ns = 0;  ///< its start, on its clock, ns since the epoch
  bool assigning = false;  ///< it has published an assignment
  int32_t coordinator = 0;
  int32_t pid = 0;
  std::string host;  ///< at most kMaxHostName characters

  static constexpr size_t kMaxHostName = 255;
};

/// Whether coordinator `a` keeps the domain over `b` when both are there:
/// one that is assigning over one that is not (a coordinator at work is
/// never displaced by a newcomer, whatever the clocks say); else the one
/// that started first; on a tie, the lower instance id. Exactly one of two
/// different coordinators outranks the other.
inline bool outranks(const CoordinatorPresence& a, const CoordinatorPresence& b) {
  if (a.assigning != b.assigning) return a.assigning;
  return std::tie(a.started_ns, a.instance) < std::tie(b.started_ns, b.instance);
}

}  // namespace termes::dds
