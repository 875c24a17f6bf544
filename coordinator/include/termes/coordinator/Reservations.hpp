#pragma once
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "termes/core/HeightMap.hpp"
#include "termes/sim/RestartSafety.hpp"

namespace termes::coordinator {

/// Robot id meaning "nobody".
inline constexpr int32_t kNobody = -1;

/// The space-time reservation table: for every cell, which robot stands on
/// it at which time, and the cell's height as a function of time, built
/// from every block action already promised. Time t is the start of tick t.
/// New block actions only ever go after every promised use of their cell
/// (last_use), so a reserved walk never sees a height other than the one it
/// was planned against.
class Reservations {
 public:
  Reservations(Grid grid, const HeightMap& start);

  const Grid& grid() const { return grid_; }
  /// Height of `cell` at the start of tick `time`, counting promised actions.
  int32_t height(int32_t cell, int64_t time) const;
  /// The lowest and highest height of `cell` from time `from` on, counting
  /// promised actions: a walk from then on meets no other height there.
  std::pair<int32_t, int32_t> height_range(int32_t cell, int64_t from) const;
  /// The robot on `cell` at the start of tick `time`, or kNobody. A parked
  /// robot occupies its cell at every time.
  int32_t occupant(int32_t cell, int64_t time) const;
  /// True if a block action on `cell` at tick `time - 1` or `time` forbids
  /// anyone from standing there at `time`.
  bool acted_around(int32_t cell, int64_t time) const;
  /// The maximal time spans [a, b], from `from` on, in which `cell` is free
  /// for `robot`: nobody else on it and no block action forbidding it. The
  /// last span ends at the largest int64_t.
  void free_times(int32_t cell, int64_t from, int32_t robot,
                  std::vector<std::pair<int64_t, int64_t>>& out) const;
  /// The first time from `from` on at which a robot promised a cell (or
  /// parked on one) could not walk off the grid on the heights of that
  /// moment, every block action promised before it done and none after:
  /// what a restart then, which drops every promise, would strand. The
  /// coordinator keeps the table free of these (see Coordinator). One
  /// breadth-first search of the grid per promised block action.
  std::optional<sim::Stranding> first_stranding(int64_t from) const;
  /// Latest time at which a promised walk or action depends on `cell`'s height.
  int64_t last_use(int32_t cell) const {
    return ghosts_ == 0 ? last_use_[cell] : latest_listed_use(cell);
  }
  /// Changes whenever a promised block action changes the heights; a copy
  /// keeps it until either changes them. What depends on the heights alone
  /// can be cached under it.
  uint64_t heights_version() const { return heights_version_; }
  /// From this time on, every promised trip is over: the grid is empty and
  /// the heights no longer change.
  int64_t quiet_from() const { return quiet_from_; }

  void reserve_position(int32_t robot, int32_t cell, int64_t time);
  /// A robot found on the grid with no trip yet holds its cell until unparked.
  void park(int32_t robot, int32_t cell) { parked_[cell] = robot; }
  void unpark(int32_t cell) { parked_[cell] = kNobody; }
  /// Promises a block action on `cell` at tick `tick`; requires tick > last_use(cell).
  void reserve_action(int32_t cell, int64_t tick, int32_t delta);
  /// Takes back the block action promised on `cell` at `tick`, which must
  /// be the cell's last use: nothing planned relies on it.
  void withdraw_last_action(int32_t cell, int64_t tick);
  void extend_quiet_from(int64_t time);
  /// Drops `robot`'s positions from `time` on, to plan them again; last_use
  /// then counts only what is left.
  void release(int32_t robot, int64_t time);
  /// Answers every query as if release(robot, time) had been called, until
  /// unghost(): a what-if without a copy of the table. Up to four robots at
  /// once (a convoy's pair of leaders, the robots a trip overtakes).
  void ghost(int32_t robot, int64_t time);
  void unghost() { ghosts_ = 0; }
  /// Drops what lies before `time`; queries about earlier times are then invalid.
  void forget_before(int64_t time);

 private:
  struct Stay {
    int64_t time;
    int32_t robot;
  };
  struct Change {
    int64_t tick;
    int32_t height_after;
  };
  bool ghosted(const Stay& s) const {
    for (int i = 0; i < ghosts_; ++i)
      if (s.robot == ghost_[i] && s.time >= ghost_from_[i]) return true;
    return false;
  }
  /// The latest stay or block action still listed for `cell`, a ghost's
  /// stays left out.
  int64_t latest_listed_use(int32_t cell) const;
  Grid grid_;
  static constexpr int kMaxGhosts = 4;
  int32_t ghost_[kMaxGhosts] = {kNobody, kNobody, kNobody, kNobody};
  int64_t ghost_from_[kMaxGhosts] = {0, 0, 0, 0};
  int ghosts_ = 0;
  std::vector<int32_t> base_;                 // heights before every change still listed
  std::vector<std::vector<Stay>> stays_;      // per cell, sorted by time
  std::vector<std::vector<Change>> changes_;  // per cell, sorted by tick
  std::vector<int64_t> last_use_;
  std::vector<int32_t> parked_;
  int64_t quiet_from_ = 0;
  uint64_t heights_version_ = 0;
};

}  // namespace termes::coordinator
