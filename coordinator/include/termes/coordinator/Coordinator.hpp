#pragma once
#include <cstdint>
#include <deque>
#include <optional>
#include <queue>
#include <tuple>
#include <vector>

#include "termes/coordinator/Reservations.hpp"
#include "termes/coordinator/TripPlanner.hpp"
#include "termes/core/Plan.hpp"
#include "termes/core/Schedule.hpp"
#include "termes/planner/TaskGraph.hpp"

namespace termes::coordinator {

/// Tuning of the coordinator core.
struct CoordinatorOptions {
  /// Search effort per trip before falling back to waiting for a quiet grid.
  int64_t max_expansions = 200'000;
  /// Ready tasks, most urgent first, that a free robot tries before it
  /// takes the one whose trip ends first.
  int32_t candidates = 4;
  /// Ready tasks go by layer before urgency: adds lowest first, removes
  /// highest first, so the structure stays a staircase and trips stay
  /// short; critical-path priority orders each layer. Off: urgency alone.
  /// Neither wins everywhere (sim::TaskOrder measures both).
  bool layered = false;
  /// Robots out on the grid that the trips of one tick may, in all, try as
  /// a convoy's leader (see Coordinator); 0 = no convoys. It bounds the
  /// cost of a tick in which many robots set out. With overtake_group 2,
  /// 2 rather than 1 gives 1331 ticks fewer over `termes bench robots`'s
  /// 81 cells (Eiffel rmst, 8 robots: 2026 to 1980), and disney_hall with
  /// 32 robots plans a tick in about the same median time.
  int32_t convoy_leaders = 2;
  /// Ticks a trip must wait for others before a convoy is tried for it.
  int64_t convoy_min_wait = 4;
  /// Ticks sooner the trip must be back for a convoy to be worth it.
  int64_t convoy_min_gain = 4;
  /// Most moves a convoy's leader may walk on, away from the trip, to wait
  /// out of its way where no neighbour of its cell is (up a spiral ramp);
  /// below 2, it only ever waits on its cell or a neighbour.
  int32_t convoy_retreat_steps = 4;
  /// Where a trip needs two leaders out of its way (the two last steps of a
  /// spiral), both may retreat together.
  bool convoy_pairs = true;
  /// Search effort for each what-if trip of a convoy.
  int64_t convoy_max_expansions = 2000;
  /// A trip that waits for a robot not yet out of the reservoir may go
  /// first: that robot's trip is planned again around it (see Coordinator).
  bool overtakes = true;
  /// Most ticks an overtaken robot's block may come later than promised,
  /// in steps of two (a block stood on comes two ticks after the one below
  /// it at the soonest).
  int32_t overtake_delay = 4;
  /// Most robots one trip may overtake at once, the robots for the chain's
  /// last blocks before its own; also the tries (one per group size) that
  /// the trips of one tick may make in all, which bounds a tick's cost.
  /// 2 lets a trip get ahead of the two robots for a spiral's last blocks
  /// (`--overtake-group`; see convoy_leaders for what the two cost).
  int32_t overtake_group = 2;
  /// Overtakes are tried only while at most this many other tasks are
  /// ready: with more, free robots have other work, and a chain is not
  /// what holds the team back.
  int32_t overtake_ready = 2;
  /// A chain of blocks on a one-lane ramp, each standing on the one before
  /// (or, removing, each the one the last stood on), may go as a train:
  /// robots free now or soon take it together, the deepest robot in the
  /// lane up first, and the blocks come two ticks apart (see Coordinator). On
  /// Table 2 it gains up to 4.5 % with 16 robots, and within 1 % either way
  /// with 8 or fewer.
  bool trains = true;
  /// Fewest and most blocks in a train.
  int32_t train_min = 2;
  int32_t train_max = 8;
  /// Most ticks a train's first block may come later than on its own trip:
  /// the robots for the later blocks must be in the lane before it. With
  /// trips planned in act order, 10 against 4: Table 2 with rmst plans at
  /// K = 1 to 16, 277 ticks fewer in sum (Eiffel with 8 robots 2088 to 2026).
  int32_t train_wait = 10;
  /// Robots still out on a trip join a train if back within this many ticks.
  int32_t train_horizon = 16;
};

/// Counters the coordinator keeps while it runs.
struct CoordinatorStats {
  int64_t trips = 0;
  int64_t quiet_waits = 0;  ///< trips whose search ran out and waited for an empty grid
  int64_t expansions = 0;
  int64_t reassignments = 0;  ///< unfinished tasks returned to the ready set by a departure
  int64_t evacuations = 0;    ///< robots found on the grid and taken off it
  int64_t convoys = 0;        ///< trips for which a robot out on the grid waited (convoys)
  int64_t retreats = 0;       ///< leaders that walked on to wait out of a convoy's way
  int64_t pair_retreats = 0;  ///< convoys in which two leaders retreated together
  int64_t overtakes = 0;      ///< trips planned again, still in the reservoir, behind a later one
  int64_t trains = 0;         ///< chains taken by several robots at once
  int64_t train_trips = 0;    ///< trips in those trains
  int64_t restart_safe_delays = 0;  ///< trips started later so that no restart strands a robot

  CoordinatorStats& operator+=(const CoordinatorStats& o) {
    trips += o.trips;
    quiet_waits += o.quiet_waits;
    expansions += o.expansions;
    reassignments += o.reassignments;
    idle_ticks += o.idle_ticks;
    evacuations += o.evacuations;
    convoys += o.convoys;
    retreats += o.retreats;
    pair_retreats += o.pair_retreats;
    overtakes += o.overtakes;
    trains += o.trains;
    train_trips += o.train_trips;
    restart_safe_delays += o.restart_safe_delays;
    return *this;
  }
  int64_t idle_ticks = 0;  ///< robot-ticks in the reservoir with no ready task to take
};

/// The coordinator core, free of middleware: list scheduling of the task
/// DAG with critical-path priority, and conflict-free trips planned in space
/// and time. Drive it one tick at a time with step().
///
/// Allocation: a robot back in the reservoir continues its task, or takes
/// the ready task of highest priority, so faster robots do more. A task is
/// ready once every predecessor has all its trips planned: the trip planner
/// then sees their promised actions in the height timeline and cannot act
/// before the cells it needs are right.
///
/// Why this cannot deadlock: a robot only leaves the reservoir with a whole
/// trip, out and back, that conflicts with no promise made before it, and
/// promises are never revised but for convoy leaders' ways back and the
/// trips of robots still in the reservoir (overtakes, both below).
/// Waiting happens in the reservoir, where
/// nobody collides, or on cells the waiting robot has reserved. A head-on
/// meeting on a one-lane ramp is never planned, because the later robot's
/// trip is searched around the earlier one's. And a trip always exists:
/// from the time every promised trip is over (Reservations::quiet_from) the
/// grid is empty and static, and since every task DAG predecessor of the
/// trip has been planned and no successor has, the cells of its plan route
/// hold exactly their heights at that step of the sequential plan
/// (TaskGraph), so the plan's own walk is legal then.
///
/// Convoys: trips planned one at a time, each back as early as it can be,
/// make a one-lane ramp serial, since a robot that follows another up must
/// come down first and cannot pass it. So a new trip may revise the one
/// part of a promise that nothing has been built on: the way back of a
/// robot out on the grid. That robot (the leader) then holds its cell from
/// its action on, the new trip is planned around it, and the leader's way
/// back is planned again, around everything. Where the new trip needs the
/// leader's cell and every neighbour, as on a spiral ramp whose next block
/// stands on the one the leader just placed, the leader first walks on, a
/// few steps up the ramp, and waits there; a robot right behind two such
/// leaders has both walk on together. The coordinator keeps this if the new
/// trip comes back sooner and the return times of all sum to no more than
/// before. Only the leader's
/// own future positions change, and they are planned around every other
/// promise, so all stay pairwise free of conflicts.
///
/// Overtakes: up a one-lane ramp whose blocks each stand on the one before,
/// the robot for the next block must get ahead of the robot for this one,
/// wait higher up, and step back onto the block once it is placed; the
/// other can only get out of the lane after it, below. So a new trip that
/// waits for robots whose trips have not yet left the reservoir (the ones
/// for the chain's last blocks before its own) may be planned as if their
/// walks were not there, but for their blocks, and their whole trips are
/// then planned again around it. Each block keeps its tick, on which
/// everything planned since relies, but the nearest one's, which may come
/// up to overtake_delay ticks later if nothing planned uses its cell after
/// it. It is kept if all are back, in sum, no later than before. A trip
/// planned again is a whole trip out of the reservoir and back, around
/// every promise, like any other.
///
/// Trains: a chain of blocks up a one-lane ramp, each standing on the one
/// before (or, taking a ramp down, each the one the last robot stood on),
/// needs its robots in the lane in the reverse of the order they act in,
/// which trips planned one at a time never give. So when such a chain
/// becomes ready, robots free now or back within train_horizon ticks take
/// it together: its blocks are promised two ticks apart, the cells they
/// are placed from held, and the trips planned in the order the blocks
/// come, each around the ones acting before it: the deepest robot in the
/// lane (building, the last block's; taking down, the first's, whose robot
/// steps on onto the cell it freed) must then get in ahead of those, or
/// the train is not taken. A robot still out gets
/// its train trip when it is back (Robot::next), and is meanwhile never a
/// convoy's leader nor overtaken, so its current trip stays as promised.
/// It is kept if the last block comes sooner than with one trip after the
/// other and the robots are back no later in sum. Every train trip is a
/// whole trip from the reservoir, planned around every promise.
///
/// Restarts: a restart (or a lost robot, which resumes the build the same
/// way) drops every promise, so a robot on the grid then must be able to
/// walk off on the heights as they stand, though its own way back may have
/// counted on blocks others had yet to build. So every change to the table
/// (a trip, a convoy, an overtake, a train) is kept only if, at every
/// future time, each robot promised a cell then can walk off the grid on
/// the heights of that time (Reservations::first_stranding). A plain trip
/// that fails it starts later instead, at worst on the quiet grid, where it
/// never fails; the other changes are not made. Since the table starts
/// empty and time only carries out its promises, no restart between two
/// ticks ever strands a robot. A tick applied only in part (a robot that
/// fails or is lost in it) is not covered where it changes two cells.
class Coordinator {
 public:
  Coordinator(const Plan& plan, const planner::TaskGraph& graph, CoordinatorOptions options = {});

  /// A robot joins, free from the current tick, and returns its id. It is in
  /// the reservoir, or, when a build resumes after a failure or a restart,
  /// on `cell`: then its first trip takes it off the grid, planned before
  /// any new work, closest to the boundary first.
  int32_t add_robot(int32_t cell = kNobody);
  /// The robot leaves the next time it is back in the reservoir; the rest of
  /// its task, if any, goes back to the ready set.
  void remove_robot(int32_t robot);

  /// Plans and returns what every robot does in tick now(), sorted by robot,
  /// then advances time by one tick.
  std::vector<ScheduleEvent> step();

  /// Every action is done and every robot is back in the reservoir.
  bool finished() const;
  int64_t now() const { return now_; }
  /// The heights at the start of tick now().
  const HeightMap& heights() const { return heights_; }
  int32_t robots_ever() const { return static_cast<int32_t>(robots_.size()); }
  int32_t robots_active() const;
  bool active(int32_t robot) const { return robots_[robot].active; }
  /// The tick at which trip `trip` of the task graph acts, or -1 if it is
  /// not planned yet.
  int64_t action_tick(int64_t trip) const { return action_tick_[trip]; }
  const CoordinatorStats& stats() const { return stats_; }
  int64_t trips_left() const { return static_cast<int64_t>(graph_.trips.size()) - trips_planned_; }

 private:
  /// A train's trip for a robot still out on its current one: promised in
  /// the table, and the robot's own from the time it is back.
  struct Pending {
    int32_t task;
    int64_t trip;
    PlannedTrip planned;
  };
  struct Robot {
    bool active = true;
    bool leaving = false;
    int32_t task = -1;                 ///< the task it works on, or -1
    int32_t parked_on = kNobody;       ///< the cell it was found on, until its way out is planned
    int64_t free_from = 0;             ///< time it is back in the reservoir
    std::deque<ScheduleEvent> events;  ///< of its current trip, still to come
    std::vector<ScheduleEvent> events_all;  ///< of its current trip, from its start
    int64_t act_tick = -1;                  ///< of the current trip; -1: none
    int64_t trip = -1;                      ///< the task graph's trip it is on
    std::optional<Pending> next;            ///< a train's trip after this one
  };
  struct TaskState {
    int32_t next_trip = 0;  ///< trips of the task already planned
    int32_t waiting_for = 0;
  };
  void assign(int32_t robot);
  void evacuate_parked();
  TripRequest request(int32_t robot, int32_t task) const;
  PlannedTrip plan_for(int32_t robot, int32_t task) const;
  /// Tries `robot`'s trip for `task` behind a leader (see the class
  /// comment). On success `trip` is the new trip, already in the table
  /// with the leader's new way back, and it returns true.
  bool try_convoy(int32_t robot, int32_t task, PlannedTrip& trip);
  /// Tries `robot`'s trip for `task` ahead of a robot still in the
  /// reservoir whose trip is in its way (see the class comment). On success
  /// `trip` is the new trip, already in the table with the other's trip
  /// planned again, and it returns true.
  bool try_overtake(int32_t robot, int32_t task, PlannedTrip& trip);
  /// Tries `task`, whose own trip for `robot` is `trip`, and the chain
  /// after it (chain_from) as a train, with `robot` and robots that are
  /// free now or soon. On success every trip is in the table and promised,
  /// and it returns true.
  bool try_train(int32_t robot, int32_t task, const PlannedTrip& trip);
  /// `task` and, at most `most` in all, the single-trip tasks after it that
  /// wait for nothing but the one before and act next to it on the ramp it
  /// builds or takes down.
  std::vector<int32_t> chain_from(int32_t task, size_t most) const;
  /// Marks the cells `trip` stands on (scratch, valid until the next call).
  const std::vector<char>& cells_of(const PlannedTrip& trip);
  /// A robot out on the grid whose way back a convoy revises: it is on
  /// `cell` at time `hold`, and its events from then on are its way back.
  struct Leader {
    int32_t robot;
    int64_t hold;
    int32_t cell;
  };
  /// The convoy where the trip needs a leader's cell and every neighbour:
  /// `leaders`, the one nearest the trip first, walk on to cells out of its
  /// way and wait there, and come back behind it, nearest first. Kept if
  /// the trip gains and the return times sum to no more than before.
  /// `released` is the table with every leader released from its hold on.
  bool try_retreat(int32_t robot, const TripRequest& req, PlannedTrip& trip,
                   const std::vector<Leader>& leaders, Reservations released);
  /// Where `robot` is at `time` on its current trip, or kNobody.
  int32_t cell_at(int32_t robot, int64_t time) const;
  /// Replaces `leader`'s events from `hold` on by `back`.
  void revise_way_back(int32_t leader, int64_t hold, const PlannedTrip& back);
  /// Reserves `trip` and records it, unless a restart while it is out
  /// could strand a robot (Reservations::first_stranding); then the trip is
  /// planned again to start later, until none could.
  void commit(int32_t robot, int32_t task, PlannedTrip trip);
  /// commit() without the reservation: the table already holds the trip.
  void record(int32_t robot, int32_t task, const PlannedTrip& trip);
  /// The robot's side of record(): `planned` is its trip now.
  void install(int32_t robot, int32_t task, int64_t trip, const PlannedTrip& planned);
  /// The task's side of record(): its next trip acts at planned.action_tick.
  /// True if that was its last trip, which may make its successors ready.
  bool promise(int32_t task, const PlannedTrip& planned);
  void push_ready(int32_t task);

  const planner::TaskGraph& graph_;
  CoordinatorOptions options_;
  Reservations table_;
  HeightMap heights_;
  int64_t now_ = 0;
  std::vector<Robot> robots_;
  std::vector<TaskState> tasks_;
  std::priority_queue<std::tuple<int32_t, int64_t, int32_t>> ready_;  // (layer, priority, -task)
  int64_t trips_planned_ = 0;
  std::vector<int64_t> action_tick_;
  CoordinatorStats stats_;
  std::vector<char> scratch_cells_;  // cells_of's marks
  int32_t convoy_tries_left_ = 0;    // in this tick
  int32_t overtake_tries_left_ = 0;  // in this tick
  int64_t train_tried_at_ = -1;      // the last tick a train was tried
};

}  // namespace termes::coordinator
