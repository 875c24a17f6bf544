#include "termes/sim/RestartSafety.hpp"

#include <vector>

#include "termes/sim/WorldRules.hpp"

namespace termes::sim {

std::optional<Stranding> first_stranding(const Schedule& schedule) {
  const Grid& g = schedule.workspace;
  HeightMap h = schedule.start();
  std::vector<int32_t> at(static_cast<size_t>(schedule.robots), -1);  // -1: off the grid
  std::vector<bool> reach = reachable_cells(g, h.data());
  const auto& events = schedule.events;
  for (size_t i = 0; i < events.size();) {
    const int64_t tick = events[i].tick;
    bool heights_changed = false;
    for (; i < events.size() && events[i].tick == tick; ++i) {
      const ScheduleEvent& e = events[i];
      switch (e.action) {
        case RobotAction::Enter:
        case RobotAction::Move: at[static_cast<size_t>(e.robot)] = e.cell; break;
        case RobotAction::Exit: at[static_cast<size_t>(e.robot)] = -1; break;
        case RobotAction::Place:
          h.data()[e.cell] += 1;
          heights_changed = true;
          break;
        case RobotAction::Remove:
          h.data()[e.cell] -= 1;
          heights_changed = true;
          break;
      }
    }
    // The state after this tick holds at the start of every tick up to the
    // next event, so one look covers them all.
    if (heights_changed) reach = reachable_cells(g, h.data());
    for (size_t k = 0; k < at.size(); ++k)
      if (at[k] >= 0 && !reach[static_cast<size_t>(at[k])])
        return Stranding{tick + 1, static_cast<int32_t>(k), at[k], h.data()[at[k]]};
  }
  return std::nullopt;
}

}  // namespace termes::sim
