#pragma once
#include <cstdint>
#include <vector>

#include "termes/coordinator/Build.hpp"
#include "termes/core/Plan.hpp"
#include "termes/core/Schedule.hpp"
#include "termes/planner/TaskGraph.hpp"

namespace termes::sim {

/// Something that happens between ticks.
struct TeamChange {
  enum class Kind {
    Join,     ///< a new robot joins in the reservoir
    Leave,    ///< `robot` leaves the next time it is back in the reservoir
    Restart,  ///< the coordinator restarts and resumes from the world as it stands
  };
  int64_t tick = 0;
  Kind kind = Kind::Join;
  int32_t robot = -1;
};

/// The order in which free robots take ready tasks.
enum class TaskOrder {
  Urgency,  ///< critical-path priority alone
  Layers,   ///< adds lowest first and removes highest first, then urgency
  /// Simulate a portfolio and keep the shortest schedule: both orders, each
  /// with CoordinatorOptions::candidates and with a single candidate (a
  /// free robot takes the most urgent ready task rather than the one whose
  /// trip ends first). Ties go to the given candidate count, then to
  /// urgency.
  Faster,
};

/// What to simulate.
struct SimOptions {
  int32_t robots = 1;
  planner::TaskGraphOptions tasks;
  /// Overrides coordinator.layered (and, for Faster, candidates). Layers
  /// keep Giza's rmst trips short (one robot 6343 -> 5810 ticks) but cost up
  /// to 22 % where the critical path matters more (Eiffel, row-by-row tree,
  /// 3 robots), and a single candidate is 2 % faster on Empire State and
  /// Disney Hall with 8 robots but 10 % slower on Giza, so by default the
  /// portfolio is simulated.
  TaskOrder order = TaskOrder::Faster;
  coordinator::CoordinatorOptions coordinator;
  std::vector<TeamChange> changes;  ///< applied before their tick
};

/// What a simulation produced and measured.
struct SimResult {
  Schedule schedule;
  int64_t operations = 0;
  int64_t lower_bound =
      0;  ///< TaskGraph::makespan_lower_bound for the initial team plus every join
  /// planner::uncongested_makespan for the same team: what it would need if
  /// robots never waited for one another (not a bound).
  int64_t uncongested = 0;
  int64_t tasks = 0;
  int64_t edges = 0;
  int64_t plan_ticks = 0;  ///< one robot walking the plan's own routes, trip after trip
  int64_t critical_path_ticks = 0;
  coordinator::CoordinatorStats stats;
  int64_t resumptions = 0;               ///< coordinator restarts the build resumed from
  TaskOrder order = TaskOrder::Urgency;  ///< the order this schedule was made with
  int32_t candidates = 0;                ///< and CoordinatorOptions::candidates
  /// Coordinator time per tick: over every tick, and over the ticks in
  /// which it planned at least one trip (the others cost next to nothing).
  double median_tick_seconds = 0;
  double mean_tick_seconds = 0;
  double median_planning_tick_seconds = 0;
  double max_tick_seconds = 0;
};

/// Runs a team on a plan in ticks: the coordinator core decides every
/// robot's action, and the events become a termes-schedule/1 schedule. The
/// plan must be legal (check it first); the schedule should be judged by
/// check_schedule, which shares nothing with this code but the world rules.
SimResult simulate(const Plan& plan, const SimOptions& options);

}  // namespace termes::sim
