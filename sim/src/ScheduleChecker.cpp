#include "termes/sim/ScheduleChecker.hpp"

#include <algorithm>
#include <span>
#include <vector>

#include <fmt/format.h>

#include "termes/core/Limits.hpp"
#include "termes/sim/WorldRules.hpp"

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

constexpr int32_t kOffGrid = -1;
constexpr int32_t kNobody = -1;
constexpr int32_t kStays = -2;  // next_: the robot neither moves nor exits this tick

bool is_op(RobotAction a) { return a == RobotAction::Place || a == RobotAction::Remove; }
bool arrives(RobotAction a) { return a == RobotAction::Enter || a == RobotAction::Move; }

// Replays a schedule one tick (one run of equal-tick events) at a time. Every
// per-cell array is indexed by cell and only the entries a tick touched are
// reset after it, so a tick costs O(its events), never O(cells).
class Replay {
 public:
  explicit Replay(const Schedule& s) : s_(s), g_(s.workspace) {}

  Verdict run() {
    if (Verdict v = validate()) return v;
    const HeightMap start = s_.start();
    h_.assign(start.data(), start.data() + start.size());
    const auto cells = static_cast<size_t>(g_.cells());
    occupant_.assign(cells, kNobody);
    arriver_.assign(cells, kNobody);
    changer_.assign(cells, kNobody);
    const auto robots = static_cast<size_t>(s_.robots);
    pos_.assign(robots, kOffGrid);
    next_.assign(robots, kStays);
    carry_.assign(robots, 0);
    const std::vector<ScheduleEvent>& ev = s_.events;
    for (size_t i = 0; i < ev.size();) {
      size_t j = i;
      while (j < ev.size() && ev[j].tick == ev[i].tick) ++j;
      const std::span<const ScheduleEvent> tick(ev.data() + i, j - i);
      for (const ScheduleEvent& e : tick)
        if (Verdict v = judge_alone(e)) return v;
      for (const ScheduleEvent& e : tick)
        if (Verdict v = judge_conflicts(e)) return v;
      apply(tick);
      i = j;
    }
    return judge_end();
  }

  int64_t makespan() const { return s_.events.empty() ? 0 : s_.events.back().tick + 1; }

 private:
  std::string at(int32_t cell) const { return fmt::format("({}, {})", g_.row(cell), g_.col(cell)); }
  std::string at_height(int32_t cell) const {
    return fmt::format("({}, {}) at height {}", g_.row(cell), g_.col(cell), h_[cell]);
  }
  static Verdict fail(const ScheduleEvent& e, R rule, std::string detail) {
    return ScheduleViolation{e.tick, e.robot, rule, std::move(detail)};
  }

  // What the reader guarantees, for schedules built in memory.
  Verdict validate() const {
    auto malformed = [](int64_t tick, int32_t robot, std::string detail) -> Verdict {
      return ScheduleViolation{tick, robot, R::Malformed, std::move(detail)};
    };
    if (g_.rows <= 0 || g_.cols <= 0 || int64_t{g_.rows} * g_.cols > limits::kMaxWorkspaceCells)
      return malformed(-1, -1, fmt::format("{}x{} workspace", g_.rows, g_.cols));
    auto bad_size = [&](const HeightMap& m) {
      return m.rows() != g_.rows || m.cols() != g_.cols || (m.size() > 0 && m.minCoeff() < 0);
    };
    if (bad_size(s_.target))
      return malformed(-1, -1, "target is not a non-negative height map of the workspace's size");
    if (s_.initial && bad_size(*s_.initial))
      return malformed(-1, -1, "initial is not a non-negative height map of the workspace's size");
    if (s_.robots < 0 || s_.robots > limits::kMaxRobots)
      return malformed(-1, -1, fmt::format("{} robots", s_.robots));
    const ScheduleEvent* prev = nullptr;
    for (const ScheduleEvent& e : s_.events) {
      if (e.tick < 0) return malformed(e.tick, e.robot, "negative tick");
      if (e.robot < 0 || e.robot >= s_.robots)
        return malformed(e.tick, e.robot,
                         fmt::format("robot id outside [0, {}) robots", s_.robots));
      if (prev && (e.tick < prev->tick || (e.tick == prev->tick && e.robot <= prev->robot)))
        return malformed(e.tick, e.robot,
                         fmt::format("comes after (tick {}, robot {}); events must be sorted by "
                                     "(tick, robot), one per robot per tick",
                                     prev->tick, prev->robot));
      if (static_cast<uint8_t>(e.action) > static_cast<uint8_t>(RobotAction::Exit))
        return malformed(e.tick, e.robot, "unknown action");
      if (e.action != RobotAction::Exit && (e.cell < 0 || e.cell >= g_.cells()))
        return malformed(e.tick, e.robot, fmt::format("cell {} is outside the workspace", e.cell));
      prev = &e;
    }
    return std::nullopt;
  }

  // The event on its own, against the state at the start of the tick. Also
  // records who leaves, arrives and changes what, for judge_conflicts.
  Verdict judge_alone(const ScheduleEvent& e) {
    const int32_t k = e.robot, p = pos_[k], c = e.cell;
    switch (e.action) {
      case RobotAction::Enter:
        if (p != kOffGrid) return fail(e, R::EnterOnGrid, "already on " + at(p));
        if (!g_.is_boundary(c))
          return fail(e, R::EnterNotBoundary, at(c) + " is not on the boundary");
        if (!WorldRules::can_enter(h_[c]))
          return fail(e, R::EnterTooHigh,
                      fmt::format("{}; a robot steps up at most {} from the ground", at_height(c),
                                  WorldRules::kMaxEntryHeight));
        break;
      case RobotAction::Exit:
        if (p == kOffGrid) return fail(e, R::ExitOffGrid, "not on the grid");
        if (!g_.is_boundary(p))
          return fail(e, R::ExitNotBoundary, at(p) + " is not on the boundary");
        if (!WorldRules::can_enter(h_[p]))
          return fail(e, R::ExitTooHigh,
                      fmt::format("{}; a robot steps down at most {} to the ground", at_height(p),
                                  WorldRules::kMaxEntryHeight));
        break;
      case RobotAction::Move:
        if (p == kOffGrid) return fail(e, R::MoveOffGrid, "not on the grid; enter first");
        if (!g_.adjacent(p, c))
          return fail(e, R::MoveNotAdjacent, fmt::format("from {} to {}", at(p), at(c)));
        if (!WorldRules::can_step(h_[p], h_[c]))
          return fail(e, R::MoveTooSteep, fmt::format("from {} to {}", at_height(p), at_height(c)));
        break;
      case RobotAction::Place:
        if (p == kOffGrid) {
          if (!g_.is_boundary(c))
            return fail(e, R::ReservoirPlaceNotBoundary, at(c) + " is not on the boundary");
          if (!WorldRules::can_add(0, h_[c]))
            return fail(e, R::ReservoirPlaceHeight,
                        at_height(c) + "; from the reservoir a robot places at height 0");
        } else {
          if (!carry_[k]) return fail(e, R::PlaceWithoutBlock, "placing onto " + at(c));
          if (!g_.adjacent(p, c))
            return fail(e, R::PlaceNotAdjacent,
                        fmt::format("standing on {}, placing onto {}", at(p), at(c)));
          if (!WorldRules::can_add(h_[p], h_[c]))
            return fail(e, R::PlaceHeightMismatch,
                        fmt::format("standing on {}, placing onto {}", at_height(p), at_height(c)));
        }
        break;
      case RobotAction::Remove:
        if (p == kOffGrid) {
          if (!g_.is_boundary(c))
            return fail(e, R::ReservoirRemoveNotBoundary, at(c) + " is not on the boundary");
          if (!WorldRules::can_remove(0, h_[c]))
            return fail(e, R::ReservoirRemoveHeight,
                        at_height(c) + "; from the reservoir a robot removes at height 1");
        } else {
          if (carry_[k]) return fail(e, R::RemoveWhileCarrying, "removing from " + at(c));
          if (!g_.adjacent(p, c))
            return fail(e, R::RemoveNotAdjacent,
                        fmt::format("standing on {}, removing from {}", at(p), at(c)));
          if (!WorldRules::can_remove(h_[p], h_[c]))
            return fail(
                e, R::RemoveHeightMismatch,
                fmt::format("standing on {}, removing from {}", at_height(p), at_height(c)));
        }
        break;
    }
    // First claimer wins; a later one finds it in judge_conflicts.
    if (arrives(e.action)) {
      next_[k] = c;
      if (arriver_[c] == kNobody) arriver_[c] = k;
    } else if (e.action == RobotAction::Exit) {
      next_[k] = kOffGrid;
    } else if (changer_[c] == kNobody) {
      changer_[c] = k;
    }
    return std::nullopt;
  }

  // The event against the other robots' events of the same tick.
  Verdict judge_conflicts(const ScheduleEvent& e) {
    const int32_t k = e.robot, c = e.cell;
    if (arrives(e.action)) {
      if (arriver_[c] != k)
        return fail(e, R::Collision,
                    fmt::format("robot {} also arrives on {}", arriver_[c], at(c)));
      const int32_t b = occupant_[c];
      if (b != kNobody && next_[b] == kStays)
        return fail(e, R::Collision, fmt::format("robot {} stays on {}", b, at(c)));
      if (e.action == RobotAction::Move && b != kNobody && next_[b] == pos_[k])
        return fail(e, R::Swap,
                    fmt::format("robot {} moves from {} to {} as this one moves back", b, at(c),
                                at(pos_[k])));
    } else if (is_op(e.action)) {
      if (occupant_[c] != kNobody)
        return fail(
            e, R::OpOnOccupiedCell,
            fmt::format("robot {} stands on {} at the start of the tick", occupant_[c], at(c)));
      if (arriver_[c] != kNobody)
        return fail(e, R::OpOnOccupiedCell,
                    fmt::format("robot {} arrives on {}", arriver_[c], at(c)));
      if (changer_[c] != k)
        return fail(e, R::SimultaneousOp,
                    fmt::format("robot {} also changes {}", changer_[c], at(c)));
    }
    return std::nullopt;
  }

  void apply(std::span<const ScheduleEvent> tick) {
    // Everyone leaves before anyone arrives, so following into a vacated cell works.
    for (const ScheduleEvent& e : tick)
      if (next_[e.robot] != kStays && pos_[e.robot] != kOffGrid) occupant_[pos_[e.robot]] = kNobody;
    for (const ScheduleEvent& e : tick) {
      const int32_t k = e.robot, c = e.cell;
      switch (e.action) {
        case RobotAction::Enter:
        case RobotAction::Move:
          if (e.action == RobotAction::Enter) carry_[k] = e.carry;
          pos_[k] = c;
          occupant_[c] = k;
          arriver_[c] = kNobody;
          break;
        case RobotAction::Exit:
          pos_[k] = kOffGrid;
          carry_[k] = 0;  // a carried block goes back to the reservoir
          break;
        case RobotAction::Place:
        case RobotAction::Remove:
          h_[c] += e.action == RobotAction::Place ? 1 : -1;
          // The reservoir supplies or takes the block for an off-grid robot.
          if (pos_[k] != kOffGrid) carry_[k] = e.action == RobotAction::Remove;
          changer_[c] = kNobody;
          break;
      }
      next_[k] = kStays;
    }
  }

  Verdict judge_end() const {
    const int64_t end = makespan();
    for (int32_t k = 0; k < s_.robots; ++k)
      if (pos_[k] != kOffGrid)
        return ScheduleViolation{end, k, R::RobotLeftOnGrid, "still on " + at(pos_[k])};
    const int32_t* target = s_.target.data();
    for (int32_t cell = 0; cell < g_.cells(); ++cell)
      if (h_[cell] != target[cell])
        return ScheduleViolation{
            end, -1, R::FinalHeightMismatch,
            fmt::format("{} has height {}, the target is {}", at(cell), h_[cell], target[cell])};
    if (s_.makespan != end)
      return ScheduleViolation{
          end, -1, R::MakespanMismatch,
          s_.events.empty()
              ? fmt::format("makespan {} claimed, but there are no events, so it is 0", s_.makespan)
              : fmt::format("makespan {} claimed, but the last event is at tick {}, so it is {}",
                            s_.makespan, end - 1, end)};
    return std::nullopt;
  }

  const Schedule& s_;
  const Grid g_;
  std::vector<int32_t> h_;         // per cell: current heights
  std::vector<int32_t> occupant_;  // per cell: robot on it at the start of the tick
  std::vector<int32_t> arriver_;   // per cell: first robot entering or moving onto it this tick
  std::vector<int32_t> changer_;   // per cell: first robot placing or removing on it this tick
  std::vector<int32_t> pos_;       // per robot: its cell, or kOffGrid
  std::vector<int32_t> next_;      // per robot: where it goes this tick (kStays, kOffGrid, cell)
  std::vector<uint8_t> carry_;     // per robot: carries a block (meaningful on the grid only)
};

}  // namespace

ScheduleCheckResult check_schedule(const Schedule& schedule) {
  ScheduleCheckResult result;
  Replay replay(schedule);
  result.violation = replay.run();
  result.operations = schedule.operations();
  for (const ScheduleEvent& e : schedule.events)
    result.makespan = std::max(result.makespan, e.tick + 1);
  return result;
}

}  // namespace termes::sim
