#include "termes/sim/ScheduleChecker.hpp"

#include <algorithm>
#include <vector>

#include <fmt/format.h>

#include "termes/core/Limits.hpp"
#include "termes/sim/WorldModel.hpp"

namespace termes::sim {

std::string_view rule_name(ScheduleRule rule) {
  using R = ScheduleRule;
  switch (rule) {
    case R::Malformed: return "malformed";
    case R::EnterOnGrid: return "enter-on-grid";
    case R::EnterNotBoundary: return "enter-not-boundary";
    case R::EnterTooHigh: return "enter-too-high";
    case R::ExitOffGrid: return "exit-off-grid";
    case R::ExitNotBoundary: return "exit-not-boundary";
    case R::ExitTooHigh: return "exit-too-high";
    case R::MoveOffGrid: return "move-off-grid";
    case R::MoveNotAdjacent: return "move-not-adjacent";
    case R::MoveTooSteep: return "move-too-steep";
    case R::PlaceWithoutBlock: return "place-without-block";
    case R::PlaceNotAdjacent: return "place-not-adjacent";
    case R::PlaceHeightMismatch: return "place-height-mismatch";
    case R::RemoveWhileCarrying: return "remove-while-carrying";
    case R::RemoveNotAdjacent: return "remove-not-adjacent";
    case R::RemoveHeightMismatch: return "remove-height-mismatch";
    case R::ReservoirPlaceNotBoundary: return "reservoir-place-not-boundary";
    case R::ReservoirPlaceHeight: return "reservoir-place-height";
    case R::ReservoirRemoveNotBoundary: return "reservoir-remove-not-boundary";
    case R::ReservoirRemoveHeight: return "reservoir-remove-height";
    case R::Collision: return "collision";
    case R::Swap: return "swap";
    case R::OpOnOccupiedCell: return "op-on-occupied-cell";
    case R::SimultaneousOp: return "simultaneous-op";
    case R::RobotLeftOnGrid: return "robot-left-on-grid";
    case R::FinalHeightMismatch: return "final-height-mismatch";
    case R::MakespanMismatch: return "makespan-mismatch";
  }
  return "?";
}

std::string ScheduleCheckResult::message() const {
  if (!violation) return "ok";
  const ScheduleViolation& v = *violation;
  const std::string_view name = rule_name(v.rule);
  if (v.tick < 0) return fmt::format("schedule: {}: {}", name, v.detail);
  if (v.robot < 0) return fmt::format("tick {}: {}: {}", v.tick, name, v.detail);
  return fmt::format("tick {} robot {}: {}: {}", v.tick, v.robot, name, v.detail);
}

namespace {

using R = ScheduleRule;
using Verdict = std::optional<ScheduleViolation>;

// What the reader guarantees, for schedules built in memory: checked for the
// whole schedule before any tick is replayed.
Verdict validate(const Schedule& s) {
  const Grid& g = s.workspace;
  auto malformed = [](int64_t tick, int32_t robot, std::string detail) -> Verdict {
    return ScheduleViolation{tick, robot, R::Malformed, std::move(detail)};
  };
  if (g.rows <= 0 || g.cols <= 0 || int64_t{g.rows} * g.cols > limits::kMaxWorkspaceCells)
    return malformed(-1, -1, fmt::format("{}x{} workspace", g.rows, g.cols));
  auto bad_size = [&](const HeightMap& m) {
    return m.rows() != g.rows || m.cols() != g.cols || (m.size() > 0 && m.minCoeff() < 0);
  };
  if (bad_size(s.target))
    return malformed(-1, -1, "target is not a non-negative height map of the workspace's size");
  if (s.initial && bad_size(*s.initial))
    return malformed(-1, -1, "initial is not a non-negative height map of the workspace's size");
  if (s.robots < 0 || s.robots > limits::kMaxRobots)
    return malformed(-1, -1, fmt::format("{} robots", s.robots));
  const ScheduleEvent* prev = nullptr;
  for (const ScheduleEvent& e : s.events) {
    if (e.tick < 0) return malformed(e.tick, e.robot, "negative tick");
    if (e.robot < 0 || e.robot >= s.robots)
      return malformed(e.tick, e.robot, fmt::format("robot id outside [0, {}) robots", s.robots));
    if (prev && (e.tick < prev->tick || (e.tick == prev->tick && e.robot <= prev->robot)))
      return malformed(e.tick, e.robot,
                       fmt::format("comes after (tick {}, robot {}); events must be sorted by "
                                   "(tick, robot), one per robot per tick",
                                   prev->tick, prev->robot));
    if (static_cast<uint8_t>(e.action) > static_cast<uint8_t>(RobotAction::Exit))
      return malformed(e.tick, e.robot, "unknown action");
    if (e.action != RobotAction::Exit && (e.cell < 0 || e.cell >= g.cells()))
      return malformed(e.tick, e.robot, fmt::format("cell {} is outside the workspace", e.cell));
    prev = &e;
  }
  return std::nullopt;
}

int64_t makespan_of(const Schedule& s) { return s.events.empty() ? 0 : s.events.back().tick + 1; }

// Every robot off the grid, the target standing, the makespan as claimed.
Verdict judge_end(const Schedule& s, const WorldModel& world) {
  const Grid& g = s.workspace;
  const auto at = [&](int32_t cell) { return fmt::format("({}, {})", g.row(cell), g.col(cell)); };
  const int64_t end = makespan_of(s);
  if (const auto on_grid = world.robots_on_grid(); !on_grid.empty())
    return ScheduleViolation{end, on_grid.front().first, R::RobotLeftOnGrid,
                             "still on " + at(on_grid.front().second)};
  const int32_t* target = s.target.data();
  for (int32_t cell = 0; cell < g.cells(); ++cell)
    if (world.height(cell) != target[cell])
      return ScheduleViolation{end, -1, R::FinalHeightMismatch,
                               fmt::format("{} has height {}, the target is {}", at(cell),
                                           world.height(cell), target[cell])};
  if (s.makespan != end)
    return ScheduleViolation{
        end, -1, R::MakespanMismatch,
        s.events.empty()
            ? fmt::format("makespan {} claimed, but there are no events, so it is 0", s.makespan)
            : fmt::format("makespan {} claimed, but the last event is at tick {}, so it is {}",
                          s.makespan, end - 1, end)};
  return std::nullopt;
}

// Replays a schedule one tick (one run of equal-tick events) at a time
// through the world model, which judges each tick in O(its events).
Verdict replay(const Schedule& s) {
  if (Verdict v = validate(s)) return v;
  WorldModel world(s.start());
  world.reserve_robots(s.robots);
  const std::vector<ScheduleEvent>& ev = s.events;
  for (size_t i = 0; i < ev.size();) {
    size_t j = i;
    while (j < ev.size() && ev[j].tick == ev[i].tick) ++j;
    if (Verdict v = world.apply_tick(ev[i].tick, {ev.data() + i, j - i})) return v;
    i = j;
  }
  return judge_end(s, world);
}

}  // namespace

ScheduleCheckResult check_schedule(const Schedule& schedule) {
  ScheduleCheckResult result;
  result.violation = replay(schedule);
  result.operations = schedule.operations();
  for (const ScheduleEvent& e : schedule.events)
    result.makespan = std::max(result.makespan, e.tick + 1);
  return result;
}

}  // namespace termes::sim
