#pragma once
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "termes/coordinator/Reservations.hpp"
#include "termes/core/Plan.hpp"
#include "termes/core/Schedule.hpp"

namespace termes::coordinator {

/// One block action for one robot, to be turned into a trip.
struct TripRequest {
  int32_t robot = 0;
  Op op = Op::Add;
  int32_t cell = 0;
  int64_t earliest = 0;  ///< the trip starts no earlier than this
  /// Where the robot is at `earliest`: the reservoir, or a cell. A robot
  /// found on the grid (after a restart or a failure) is evacuated: its trip
  /// only goes back to the reservoir, and `op` and `cell` are ignored.
  int32_t start_cell = kNobody;
  /// If >= 0, the block action is promised in the table already, at this
  /// tick: the trip acts then and only then, and the heights it plans on
  /// already count it. A trip planned again around a newer one keeps the
  /// tick that everything planned since relies on.
  int64_t act_at = -1;
  bool evacuate() const { return start_cell != kNobody; }
};

/// A whole trip, reservoir to reservoir, free of conflicts with every
/// promise in the table it was planned against.
struct PlannedTrip {
  std::vector<ScheduleEvent> events;  ///< in tick order; waits are implicit
  int64_t action_tick = 0;
  int64_t end = 0;                ///< time the robot is back off-grid
  int64_t expansions = 0;         ///< search effort, for the coordinator's statistics
  bool waited_for_quiet = false;  ///< the search gave up and the trip starts at quiet_from()
};

/// Safe-interval path planning against the reservation table: A* over
/// (cell or reservoir, safe interval, acted yet), where a safe interval is a
/// maximal stretch of time in which nobody else is promised the cell and its
/// height is fixed, and every state is reached as early as it can be. It
/// minimises the time the robot is back off-grid, then moves any wait the
/// search left on the grid to the reservoir where the table allows. The
/// robot may take any legal walk on the heights as they will be, wait on a
/// cell, or wait off-grid, where nobody collides. If `max_expansions` runs
/// out it plans again from quiet_from(), which always succeeds when the trip
/// is legal on the heights the world settles to. Returns nullopt only if it
/// is not. With `end_before`, it looks only for a trip back before that time
/// (no fallback), and returns nullopt as soon as none can be: a cheap way to
/// compare alternatives.
std::optional<PlannedTrip> plan_trip(const Reservations& table, const TripRequest& request,
                                     int64_t max_expansions,
                                     int64_t end_before = std::numeric_limits<int64_t>::max());

/// True if `events`, one robot's trip for `request` from `request.earliest`,
/// obey the world's rules and every promise in `table`: a replay of the
/// trip against the table, independent of how it was searched.
bool trip_fits(const Reservations& table, const TripRequest& request,
               const std::vector<ScheduleEvent>& events);

/// Writes the trip into the table: the robot's cells at every time, and its
/// block action unless that is promised already (TripRequest::act_at).
void reserve_trip(Reservations& table, int32_t robot, const PlannedTrip& trip, int64_t start_time,
                  int32_t start_cell = kNobody, bool action_promised = false);

}  // namespace termes::coordinator
