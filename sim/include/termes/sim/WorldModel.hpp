#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "termes/core/HeightMap.hpp"
#include "termes/core/Schedule.hpp"
#include "termes/sim/ScheduleChecker.hpp"

namespace termes::sim {

/// The state of a TERMES world under the multi-robot tick rules (README,
/// "Multi-robot schedules"): the heights, and where each robot is and whether
/// it carries a block. It advances one tick at a time and refuses an illegal
/// tick whole, so the schedule checker and the simulated world node (termes
/// world) judge actions with the same code.
class WorldModel {
 public:
  /// A robot that is not on the grid: in the reservoir, or unknown.
  static constexpr int32_t kOffGrid = -1;

  /// A world with these heights and every robot off-grid.
  explicit WorldModel(HeightMap heights);

  /// Judges every event of tick `tick` against the state at the start of
  /// the tick, exactly as check_schedule does: actions illegal on their own
  /// first, then conflicts between robots, each in robot order. If all are
  /// legal, applies them jointly and returns nullopt; otherwise changes
  /// nothing and returns the first violation. `events` must be sorted by
  /// robot, at most one per robot, all of tick `tick`, with robot ids in
  /// [0, limits::kMaxRobots) and cells inside the grid (exit: any cell);
  /// anything else is refused as ScheduleRule::Malformed. A robot without
  /// an event waits.
  std::optional<ScheduleViolation> apply_tick(int64_t tick, std::span<const ScheduleEvent> events);

  /// The robots of `events` (one tick's, as for apply_tick) that cannot
  /// arrive where the events have them because a robot in `staying` (it had
  /// an action in the tick and did not do it: its driver refused it) still
  /// stands there; and, in turn, those arriving on the cell of a robot so
  /// blocked. Without them, the rest of a tick that was legal whole is
  /// legal: staying robots only ever block arrivals.
  std::vector<int32_t> blocked_arrivals(std::span<const ScheduleEvent> events,
                                        std::span<const int32_t> staying) const;

  /// The robot vanished (its process died, or it broke down and was carried
  /// off): it leaves the grid at once, and the block it carried, if any, is
  /// lost. Nothing happens to a robot that is off-grid already.
  void remove_robot(int32_t robot);
  /// Puts a robot on `cell` (restoring a saved world). False, changing
  /// nothing, if the id or cell is out of range or the cell is occupied.
  bool place_robot(int32_t robot, int32_t cell, bool carrying);
  /// Makes room for robot ids below `robots` up front (they grow on demand).
  void reserve_robots(int32_t robots);

  const Grid& grid() const { return grid_; }
  const HeightMap& heights() const { return h_; }
  int32_t height(int32_t cell) const { return h_.data()[cell]; }
  /// The robot's cell, or kOffGrid.
  int32_t cell_of(int32_t robot) const {
    return robot >= 0 && robot < static_cast<int32_t>(pos_.size()) ? pos_[robot] : kOffGrid;
  }
  /// The robot carries a block (only meaningful on the grid).
  bool carrying(int32_t robot) const { return cell_of(robot) != kOffGrid && carry_[robot] != 0; }
  /// The robot on `cell`, or -1.
  int32_t occupant(int32_t cell) const { return occupant_[cell]; }
  /// (robot, cell) of every robot on the grid, by robot id.
  std::vector<std::pair<int32_t, int32_t>> robots_on_grid() const;
  /// Place and remove events applied so far.
  int64_t operations() const { return operations_; }

 private:
  std::optional<ScheduleViolation> validate(int64_t tick,
                                            std::span<const ScheduleEvent> events) const;
  std::optional<ScheduleViolation> judge_alone(const ScheduleEvent& e);
  std::optional<ScheduleViolation> judge_conflicts(const ScheduleEvent& e) const;
  void apply(std::span<const ScheduleEvent> events);
  void forget_claims(std::span<const ScheduleEvent> events);
  void grow(int32_t robot);

  Grid grid_;
  HeightMap h_;                    // current heights
  std::vector<int32_t> occupant_;  // per cell: robot on it at the start of the tick
  std::vector<int32_t> arriver_;   // per cell: first robot entering or moving onto it this tick
  std::vector<int32_t> changer_;   // per cell: first robot placing or removing on it this tick
  std::vector<int32_t> pos_;       // per robot: its cell, or kOffGrid
  std::vector<int32_t> next_;      // per robot: where it goes this tick (kStays, kOffGrid, cell)
  std::vector<uint8_t> carry_;     // per robot: carries a block (meaningful on the grid only)
  int64_t operations_ = 0;
};

}  // namespace termes::sim
