#pragma once
#include <cstdint>
#include <optional>

#include "termes/core/Schedule.hpp"

namespace termes::sim {

/// A robot that, at the start of `tick`, stands on `cell` at `height` with
/// no walk off the grid on the heights as they stand then.
struct Stranding {
  int64_t tick = 0;
  int32_t robot = 0;
  int32_t cell = 0;
  int32_t height = 0;
};

/// The first tick at whose start some robot on the grid has no walk off it
/// on the heights of that moment: every block action before the tick done,
/// none after. A schedule with none survives a restart of whoever runs it,
/// or the loss of any robot, between any two ticks (not in a tick applied
/// only in part, which may build some of its blocks): with the heights frozen, every
/// robot found on the grid can walk off it (the one nearest the boundary
/// along its walk first), and nothing planned but not yet built is needed.
/// Expects a schedule that check_schedule() finds legal; costs one
/// breadth-first search of the grid per tick that changes a height.
std::optional<Stranding> first_stranding(const Schedule& schedule);

}  // namespace termes::sim
