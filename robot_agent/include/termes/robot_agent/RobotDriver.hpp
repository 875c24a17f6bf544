#pragma once
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "termes/core/HeightMap.hpp"
#include "termes/core/Schedule.hpp"

namespace termes::robot_agent {

/// One action for a robot to carry out: what the coordinator assigned, and
/// what the robot may need to know of the world at the start of the tick.
struct DriverCommand {
  int32_t robot = 0;
  uint64_t sequence = 0;  ///< the assignment's sequence number
  int64_t tick = 0;
  /// nullopt: wait (the agent never passes a wait to a driver).
  std::optional<RobotAction> action;
  /// The cell entered, moved to, placed on or removed from; -1 for exit.
  int32_t cell = -1;
  bool carry = false;  ///< an enter brings a block from the reservoir
  Grid grid;
  int32_t from_cell = -1;   ///< where the robot stands now; -1 = off-grid
  int32_t from_height = 0;  ///< height of from_cell (0 off-grid) at the start of the tick
  int32_t to_height = 0;    ///< height of `cell` (0 for exit) at the start of the tick
  /// False if the world's heights for this tick had not arrived in time;
  /// from_height and to_height are then the latest known.
  bool heights_known = true;
};

/// How an action ended.
enum class DriverOutcome : uint8_t {
  Done,    ///< the robot did exactly what was asked
  Failed,  ///< it could not, and left the world as it was (a real robot that
           ///< cannot guarantee that must stop and report itself failed)
};

/// The port between the fleet protocol and one robot (after rmf_traffic's
/// schedule::Writer: the agent speaks DDS, the driver speaks to the
/// hardware). termes agent gives each of its robots a driver and calls
/// execute() once per assignment, from that robot's own thread, never two
/// at a time for one robot. A driver for a real TERMES robot maps:
///   enter (from the reservoir, carrying a block if `carry`), move, exit
///     to turning and stepping (on the level, one block up, one block
///     down: compare from_height and to_height);
///   place and remove to turning towards `cell` and putting down or picking
///     up the block in front.
/// It returns when the action is over. It must not act on a command it
/// finds impossible (a move to a cell that is not a neighbour, a climb of
/// more than one block): it returns Failed, and the coordinator replans.
/// A robot need not use this code at all: any DDS participant that speaks
/// the topics of deploy/FLEET.md is a robot.
class RobotDriver {
 public:
  virtual ~RobotDriver() = default;
  /// Carries out `command`; blocks until it is over. Must return soon
  /// (Failed, with the world unchanged where it can) once `stop` is set:
  /// the agent is shutting down.
  virtual DriverOutcome execute(const DriverCommand& command, const std::atomic<bool>& stop) = 0;
  /// One line describing the driver, for logs.
  virtual std::string describe() const = 0;
};

}  // namespace termes::robot_agent
