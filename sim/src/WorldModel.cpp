#include "termes/sim/WorldModel.hpp"

#include <algorithm>
#include <string>

#include <fmt/format.h>

#include "termes/core/Limits.hpp"
#include "termes/sim/WorldRules.hpp"

namespace termes::sim {
namespace {

using R = ScheduleRule;
using Verdict = std::optional<ScheduleViolation>;

constexpr int32_t kNobody = -1;
constexpr int32_t kStays = -2;  // next_: the robot neither moves nor exits this tick

bool arrives(RobotAction a) { return a == RobotAction::Enter || a == RobotAction::Move; }

Verdict fail(const ScheduleEvent& e, R rule, std::string detail) {
  return ScheduleViolation{e.tick, e.robot, rule, std::move(detail)};
}

}  // namespace

WorldModel::WorldModel(HeightMap heights) : grid_(grid_of(heights)), h_(std::move(heights)) {
  const auto cells = static_cast<size_t>(grid_.cells());
  occupant_.assign(cells, kNobody);
  arriver_.assign(cells, kNobody);
  changer_.assign(cells, kNobody);
}

void WorldModel::reserve_robots(int32_t robots) {
  if (robots > 0) grow(robots - 1);
}

void WorldModel::grow(int32_t robot) {
  if (robot < static_cast<int32_t>(pos_.size())) return;
  const auto n = static_cast<size_t>(robot) + 1;
  pos_.resize(n, kOffGrid);
  next_.resize(n, kStays);
  carry_.resize(n, 0);
}

std::vector<std::pair<int32_t, int32_t>> WorldModel::robots_on_grid() const {
  std::vector<std::pair<int32_t, int32_t>> out;
  for (int32_t k = 0; k < static_cast<int32_t>(pos_.size()); ++k)
    if (pos_[k] != kOffGrid) out.emplace_back(k, pos_[k]);
  return out;
}

void WorldModel::remove_robot(int32_t robot) {
  if (robot < 0 || robot >= static_cast<int32_t>(pos_.size()) || pos_[robot] == kOffGrid) return;
  occupant_[pos_[robot]] = kNobody;
  pos_[robot] = kOffGrid;
  carry_[robot] = 0;  // the block it held is lost with it
}

bool WorldModel::place_robot(int32_t robot, int32_t cell, bool carrying) {
  if (robot < 0 || robot >= limits::kMaxRobots || cell < 0 || cell >= grid_.cells()) return false;
  if (occupant_[cell] != kNobody && occupant_[cell] != robot) return false;
  grow(robot);
  if (pos_[robot] != kOffGrid) occupant_[pos_[robot]] = kNobody;
  pos_[robot] = cell;
  occupant_[cell] = robot;
  carry_[robot] = carrying;
  return true;
}

Verdict WorldModel::validate(int64_t tick, std::span<const ScheduleEvent> events) const {
  const ScheduleEvent* prev = nullptr;
  for (const ScheduleEvent& e : events) {
    auto malformed = [&](std::string detail) -> Verdict {
      return ScheduleViolation{tick, e.robot, R::Malformed, std::move(detail)};
    };
    if (e.tick != tick) return malformed(fmt::format("event of tick {} in tick {}", e.tick, tick));
    if (e.robot < 0 || e.robot >= limits::kMaxRobots)
      return malformed(fmt::format("robot id outside [0, {})", limits::kMaxRobots));
    if (prev && e.robot <= prev->robot)
      return malformed(
          fmt::format("comes after robot {}; events must be sorted by robot, one "
                      "per robot per tick",
                      prev->robot));
    if (static_cast<uint8_t>(e.action) > static_cast<uint8_t>(RobotAction::Exit))
      return malformed("unknown action");
    if (e.action != RobotAction::Exit && (e.cell < 0 || e.cell >= grid_.cells()))
      return malformed(fmt::format("cell {} is outside the workspace", e.cell));
    prev = &e;
  }
  return std::nullopt;
}

Verdict WorldModel::apply_tick(int64_t tick, std::span<const ScheduleEvent> events) {
  if (Verdict v = validate(tick, events)) return v;
  if (!events.empty()) grow(events.back().robot);
  Verdict v;
  for (const ScheduleEvent& e : events)
    if ((v = judge_alone(e))) break;
  if (!v)
    for (const ScheduleEvent& e : events)
      if ((v = judge_conflicts(e))) break;
  if (v) {
    forget_claims(events);
    return v;
  }
  apply(events);
  return std::nullopt;
}

// The event on its own, against the state at the start of the tick. Also
// records who leaves, arrives and changes what, for judge_conflicts.
Verdict WorldModel::judge_alone(const ScheduleEvent& e) {
  const Grid& g = grid_;
  const int32_t* h = h_.data();
  const auto at = [&](int32_t cell) { return fmt::format("({}, {})", g.row(cell), g.col(cell)); };
  const auto at_height = [&](int32_t cell) {
    return fmt::format("({}, {}) at height {}", g.row(cell), g.col(cell), h[cell]);
  };
  const int32_t k = e.robot, p = pos_[k], c = e.cell;
  switch (e.action) {
    case RobotAction::Enter:
      if (p != kOffGrid) return fail(e, R::EnterOnGrid, "already on " + at(p));
      if (!g.is_boundary(c)) return fail(e, R::EnterNotBoundary, at(c) + " is not on the boundary");
      if (!WorldRules::can_enter(h[c]))
        return fail(e, R::EnterTooHigh,
                    fmt::format("{}; a robot steps up at most {} from the ground", at_height(c),
                                WorldRules::kMaxEntryHeight));
      break;
    case RobotAction::Exit:
      if (p == kOffGrid) return fail(e, R::ExitOffGrid, "not on the grid");
      if (!g.is_boundary(p)) return fail(e, R::ExitNotBoundary, at(p) + " is not on the boundary");
      if (!WorldRules::can_enter(h[p]))
        return fail(e, R::ExitTooHigh,
                    fmt::format("{}; a robot steps down at most {} to the ground", at_height(p),
                                WorldRules::kMaxEntryHeight));
      break;
    case RobotAction::Move:
      if (p == kOffGrid) return fail(e, R::MoveOffGrid, "not on the grid; enter first");
      if (!g.adjacent(p, c))
        return fail(e, R::MoveNotAdjacent, fmt::format("from {} to {}", at(p), at(c)));
      if (!WorldRules::can_step(h[p], h[c]))
        return fail(e, R::MoveTooSteep, fmt::format("from {} to {}", at_height(p), at_height(c)));
      break;
    case RobotAction::Place:
      if (p == kOffGrid) {
        if (!g.is_boundary(c))
          return fail(e, R::ReservoirPlaceNotBoundary, at(c) + " is not on the boundary");
        if (!WorldRules::can_add(0, h[c]))
          return fail(e, R::ReservoirPlaceHeight,
                      at_height(c) + "; from the reservoir a robot places at height 0");
      } else {
        if (!carry_[k]) return fail(e, R::PlaceWithoutBlock, "placing onto " + at(c));
        if (!g.adjacent(p, c))
          return fail(e, R::PlaceNotAdjacent,
                      fmt::format("standing on {}, placing onto {}", at(p), at(c)));
        if (!WorldRules::can_add(h[p], h[c]))
          return fail(e, R::PlaceHeightMismatch,
                      fmt::format("standing on {}, placing onto {}", at_height(p), at_height(c)));
      }
      break;
    case RobotAction::Remove:
      if (p == kOffGrid) {
        if (!g.is_boundary(c))
          return fail(e, R::ReservoirRemoveNotBoundary, at(c) + " is not on the boundary");
        if (!WorldRules::can_remove(0, h[c]))
          return fail(e, R::ReservoirRemoveHeight,
                      at_height(c) + "; from the reservoir a robot removes at height 1");
      } else {
        if (carry_[k]) return fail(e, R::RemoveWhileCarrying, "removing from " + at(c));
        if (!g.adjacent(p, c))
          return fail(e, R::RemoveNotAdjacent,
                      fmt::format("standing on {}, removing from {}", at(p), at(c)));
        if (!WorldRules::can_remove(h[p], h[c]))
          return fail(e, R::RemoveHeightMismatch,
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
Verdict WorldModel::judge_conflicts(const ScheduleEvent& e) const {
  const auto at = [&](int32_t cell) {
    return fmt::format("({}, {})", grid_.row(cell), grid_.col(cell));
  };
  const int32_t k = e.robot, c = e.cell;
  if (arrives(e.action)) {
    if (arriver_[c] != k)
      return fail(e, R::Collision, fmt::format("robot {} also arrives on {}", arriver_[c], at(c)));
    const int32_t b = occupant_[c];
    if (b != kNobody && next_[b] == kStays)
      return fail(e, R::Collision, fmt::format("robot {} stays on {}", b, at(c)));
    if (e.action == RobotAction::Move && b != kNobody && next_[b] == pos_[k])
      return fail(e, R::Swap,
                  fmt::format("robot {} moves from {} to {} as this one moves back", b, at(c),
                              at(pos_[k])));
  } else if (is_block_action(e.action)) {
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

// Undoes the claims judge_alone recorded, so a refused tick leaves no trace.
// Only the entries the tick touched are reset: O(its events), never O(cells).
void WorldModel::forget_claims(std::span<const ScheduleEvent> events) {
  for (const ScheduleEvent& e : events) {
    next_[e.robot] = kStays;
    if (e.action != RobotAction::Exit) {
      arriver_[e.cell] = kNobody;
      changer_[e.cell] = kNobody;
    }
  }
}

std::vector<int32_t> WorldModel::blocked_arrivals(std::span<const ScheduleEvent> events,
                                                  std::span<const int32_t> staying) const {
  std::vector<int32_t> stays(staying.begin(), staying.end());
  std::vector<int32_t> blocked;
  const auto stuck = [&](int32_t robot) {
    return std::find(stays.begin(), stays.end(), robot) != stays.end();
  };
  for (bool more = true; more;) {
    more = false;
    for (const ScheduleEvent& e : events) {
      if (!arrives(e.action) || e.cell < 0 || e.cell >= grid_.cells() || stuck(e.robot)) continue;
      const int32_t b = occupant_[e.cell];
      if (b == kNobody || b == e.robot || !stuck(b)) continue;
      stays.push_back(e.robot);  // it stays too: robots following it in are blocked next
      blocked.push_back(e.robot);
      more = true;
    }
  }
  return blocked;
}

void WorldModel::apply(std::span<const ScheduleEvent> events) {
  int32_t* h = h_.data();
  // Everyone leaves before anyone arrives, so following into a vacated cell works.
  for (const ScheduleEvent& e : events)
    if (next_[e.robot] != kStays && pos_[e.robot] != kOffGrid) occupant_[pos_[e.robot]] = kNobody;
  for (const ScheduleEvent& e : events) {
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
        h[c] += e.action == RobotAction::Place ? 1 : -1;
        ++operations_;
        // The reservoir supplies or takes the block for an off-grid robot.
        if (pos_[k] != kOffGrid) carry_[k] = e.action == RobotAction::Remove;
        changer_[c] = kNobody;
        break;
    }
    next_[k] = kStays;
  }
}

}  // namespace termes::sim
