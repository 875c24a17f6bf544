#include "termes/robot_agent/SimulatedDriver.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include <fmt/format.h>

namespace termes::robot_agent {
namespace {

/// Why no robot could do `c`, or nullptr.
const char* impossible(const DriverCommand& c) {
  if (!c.action) return nullptr;
  const Grid& g = c.grid;
  const bool on_grid = c.from_cell >= 0;
  switch (*c.action) {
    case RobotAction::Enter:
      if (on_grid) return "enter while on the grid";
      if (!g.is_boundary(c.cell)) return "enter onto an interior cell";
      if (c.heights_known && c.to_height > 1) return "enter onto a cell higher than one block";
      return nullptr;
    case RobotAction::Exit:
      if (!on_grid) return "exit while off the grid";
      if (!g.is_boundary(c.from_cell)) return "exit from an interior cell";
      return nullptr;
    case RobotAction::Move:
      if (!on_grid) return "move while off the grid";
      if (!g.adjacent(c.from_cell, c.cell)) return "move to a cell that is not a neighbour";
      if (c.heights_known && std::abs(c.to_height - c.from_height) > 1)
        return "move that climbs more than one block";
      return nullptr;
    case RobotAction::Place:
    case RobotAction::Remove:
      if (on_grid ? !g.adjacent(c.from_cell, c.cell) : !g.is_boundary(c.cell))
        return "a block operation on a cell out of reach";
      return nullptr;
  }
  return nullptr;
}

}  // namespace

DriverOutcome SimulatedDriver::execute(const DriverCommand& c, const std::atomic<bool>& stop) {
  pose_.cell = c.from_cell;  // the agent's account of where the robot is wins
  if (const char* why = impossible(c)) {
    fmt::print(stderr, "termes agent: robot {} refuses assignment {} (tick {}): {}\n", c.robot,
               c.sequence, c.tick, why);
    return DriverOutcome::Failed;
  }
  const TimedAction timed =
      time_action(times_, c.grid, pose_, c.action, c.cell, c.carry, c.from_height, c.to_height);
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(timed.seconds * scale_));
  while (std::chrono::steady_clock::now() < end) {
    if (stop) return DriverOutcome::Failed;
    const auto left = end - std::chrono::steady_clock::now();
    std::this_thread::sleep_for(
        std::min<std::chrono::steady_clock::duration>(left, std::chrono::milliseconds(20)));
  }
  pose_ = timed.after;
  return DriverOutcome::Done;
}

std::string SimulatedDriver::describe() const {
  return fmt::format("simulated (time scale {})", scale_);
}

}  // namespace termes::robot_agent
