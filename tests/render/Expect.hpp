#pragma once
// What the pictures should show, worked out here from the plans and
// schedules directly (not through termes::render's own replay).
#include <cstdint>
#include <vector>

#include "termes/core/Plan.hpp"
#include "termes/core/Schedule.hpp"

namespace termes::test {

/// Heights after the first `step` actions of a plan.
inline HeightMap plan_heights(const Plan& plan, int64_t step) {
  HeightMap h = plan.start();
  for (int64_t i = 0; i < step; ++i) {
    const Action& a = plan.actions[static_cast<size_t>(i)];
    h.data()[a.cell] += a.op == Op::Add ? 1 : -1;
  }
  return h;
}

/// A schedule's world after every event of ticks before `tick`.
struct ScheduleState {
  HeightMap heights;
  std::vector<int32_t> cell;   ///< per robot; -1 = in the reservoir
  std::vector<bool> carrying;  ///< per robot
  int64_t operations = 0;
};

inline ScheduleState schedule_state(const Schedule& s, int64_t tick) {
  ScheduleState st{s.start(), std::vector<int32_t>(static_cast<size_t>(s.robots), -1),
                   std::vector<bool>(static_cast<size_t>(s.robots), false), 0};
  for (const ScheduleEvent& e : s.events) {
    if (e.tick >= tick) break;
    const auto k = static_cast<size_t>(e.robot);
    switch (e.action) {
      case RobotAction::Enter: st.cell[k] = e.cell, st.carrying[k] = e.carry; break;
      case RobotAction::Move: st.cell[k] = e.cell; break;
      case RobotAction::Exit: st.cell[k] = -1, st.carrying[k] = false; break;
      case RobotAction::Place:
        ++st.heights.data()[e.cell];
        ++st.operations;
        if (st.cell[k] >= 0) st.carrying[k] = false;
        break;
      case RobotAction::Remove:
        --st.heights.data()[e.cell];
        ++st.operations;
        if (st.cell[k] >= 0) st.carrying[k] = true;
        break;
    }
  }
  return st;
}

/// Blocks above their cell's goal height.
inline int64_t temporaries(const HeightMap& h, const HeightMap& goal) {
  return (h - goal).cwiseMax(0).cast<int64_t>().sum();
}

}  // namespace termes::test
