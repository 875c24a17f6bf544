#include "termes/robot_agent/ActionTimes.hpp"

namespace termes::robot_agent {
namespace {

Heading towards(const Grid& g, int32_t from, int32_t to) {
  if (g.row(to) < g.row(from)) return Heading::North;
  if (g.row(to) > g.row(from)) return Heading::South;
  return g.col(to) > g.col(from) ? Heading::East : Heading::West;
}

/// The way off the grid from boundary cell `cell` (the first side it is on).
Heading outwards(const Grid& g, int32_t cell) {
  if (g.row(cell) == 0) return Heading::North;
  if (g.row(cell) == g.rows - 1) return Heading::South;
  if (g.col(cell) == 0) return Heading::West;
  return Heading::East;
}

Heading opposite(Heading h) { return static_cast<Heading>((static_cast<int>(h) + 2) % 4); }

int quarter_turns(Heading from, Heading to) {
  const int d = (static_cast<int>(to) - static_cast<int>(from) + 4) % 4;
  return d == 3 ? 1 : d;
}

double step(const ActionTimes& t, int32_t from_height, int32_t to_height) {
  if (to_height > from_height) return t.climb_up;
  if (to_height < from_height) return t.climb_down;
  return t.move;
}

}  // namespace

TimedAction time_action(const ActionTimes& t, const Grid& g, const Pose& pose,
                        const std::optional<RobotAction>& action, int32_t cell, bool carry,
                        int32_t from_height, int32_t to_height) {
  TimedAction out{0, pose};
  if (!action) return out;
  const auto face = [&](Heading h) {
    out.seconds += t.turn * quarter_turns(pose.heading, h);
    out.after.heading = h;
  };
  switch (*action) {
    case RobotAction::Enter:
      out.seconds = (carry ? t.pick_up : 0) + step(t, 0, to_height);
      out.after = {cell, opposite(outwards(g, cell))};
      break;
    case RobotAction::Exit:
      if (pose.cell < 0) break;
      face(outwards(g, pose.cell));
      out.seconds += step(t, from_height, 0);
      out.after.cell = -1;
      break;
    case RobotAction::Move:
      if (pose.cell < 0) break;
      face(towards(g, pose.cell, cell));
      out.seconds += step(t, from_height, to_height);
      out.after.cell = cell;
      break;
    case RobotAction::Place:
    case RobotAction::Remove: {
      const double op = *action == RobotAction::Place ? t.place : t.pick_up;
      if (pose.cell < 0) {
        out.seconds = *action == RobotAction::Place ? t.pick_up + t.place : t.pick_up;
      } else {
        face(towards(g, pose.cell, cell));
        out.seconds += op;
      }
      break;
    }
  }
  return out;
}

}  // namespace termes::robot_agent
