#include "termes/coordinator/Coordinator.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "termes/core/InputError.hpp"
#include "termes/sim/WorldRules.hpp"

namespace termes::coordinator {

namespace {
// How often the reservation table drops the past.
constexpr int64_t kForgetEvery = 64;
// Cells a convoy's leader may retreat to, at most, per try.
constexpr size_t kRetreats = 8;
// How far from a trip's target the blocks of the robots it may overtake
// lie: a chain's two blocks before its own are at most two cells away.
constexpr int32_t kOvertakeReach = 2;
// The first delay of a trip that a restart could strand someone on; each
// next try doubles it.
constexpr int64_t kRestartSafeDelay = 4;
}  // namespace

Coordinator::Coordinator(const Plan& plan, const planner::TaskGraph& graph,
                         CoordinatorOptions options)
    : graph_(graph),
      options_(options),
      table_(plan.workspace, plan.start()),
      heights_(plan.start()),
      tasks_(graph.tasks.size()),
      action_tick_(graph.trips.size(), -1) {
  for (size_t t = 0; t < graph.tasks.size(); ++t) {
    tasks_[t].waiting_for = graph.predecessor_count[t];
    if (tasks_[t].waiting_for == 0) push_ready(static_cast<int32_t>(t));
  }
}

int32_t Coordinator::add_robot(int32_t cell) {
  const auto id = static_cast<int32_t>(robots_.size());
  Robot r;
  r.free_from = now_;
  if (cell != kNobody) {
    if (cell < 0 || cell >= table_.grid().cells())
      throw std::invalid_argument("add_robot: cell outside the workspace");
    if (std::any_of(robots_.begin(), robots_.end(),
                    [&](const Robot& o) { return o.parked_on == cell; }))
      throw std::invalid_argument("add_robot: two robots on one cell");
    // Evacuation only walks, so a robot the world holds where no walk leads
    // off the grid (a tower's top with every neighbour two blocks down, say)
    // can never leave; say so now rather than after planning round it.
    const Grid& g = table_.grid();
    if (!sim::reachable_cells(g, heights_.data())[static_cast<size_t>(cell)])
      throw InputError(
          "world state",
          fmt::format("robot {} stands on ({}, {}) at height {} with no way off the grid: every "
                      "way down is a step of more than one block; lift it off and restart",
                      id, g.row(cell), g.col(cell), heights_.data()[cell]));
    r.parked_on = cell;
    table_.park(id, cell);
  }
  robots_.push_back(std::move(r));
  return id;
}

void Coordinator::evacuate_parked() {
  std::vector<int32_t> order;
  for (int32_t k = 0; k < robots_ever(); ++k)
    if (robots_[k].active && robots_[k].parked_on != kNobody) order.push_back(k);
  const Grid& g = table_.grid();
  auto depth = [&](int32_t k) {
    const int32_t c = robots_[k].parked_on;
    return std::min({g.row(c), g.col(c), g.rows - 1 - g.row(c), g.cols - 1 - g.col(c)});
  };
  // Closest to the boundary first: in a lane, the robot in front goes first.
  // Distance to the boundary is not distance along a winding ramp, though:
  // a robot stuck behind another parked one can go once that one has, so
  // pass over the rest again while anybody got out.
  std::stable_sort(order.begin(), order.end(),
                   [&](int32_t a, int32_t b) { return depth(a) < depth(b); });
  bool walled_in = false;
  for (bool progress = true; progress && !order.empty();) {
    progress = false;
    walled_in = false;
    std::vector<int32_t> stuck;
    for (int32_t k : order) {
      Robot& r = robots_[k];
      const int32_t cell = r.parked_on;
      table_.unpark(cell);
      TripRequest req{k, Op::Add, cell, now_, cell};
      auto planned = plan_trip(table_, req, options_.max_expansions);
      if (!planned || planned->waited_for_quiet) {
        // Try again after the others, or next tick, when they have moved.
        table_.park(k, cell);
        walled_in = walled_in || !planned;
        stuck.push_back(k);
        continue;
      }
      reserve_trip(table_, k, *planned, now_, cell);
      stats_.expansions += planned->expansions;
      stats_.evacuations++;
      r.parked_on = kNobody;
      r.events.assign(planned->events.begin(), planned->events.end());
      r.act_tick = -1;  // no block action: never a convoy's leader
      r.free_from = planned->end;
      progress = true;
    }
    order = std::move(stuck);
  }
  // With nobody else moving and no way out, it is stuck for good.
  if (walled_in && table_.quiet_from() <= now_)
    throw std::runtime_error("coordinator: a robot is stranded on the grid with no way out");
}

void Coordinator::remove_robot(int32_t robot) {
  if (robot < 0 || robot >= robots_ever() || !robots_[robot].active)
    throw std::invalid_argument("remove_robot: no such active robot");
  robots_[robot].leaving = true;
}

int32_t Coordinator::robots_active() const {
  return static_cast<int32_t>(
      std::count_if(robots_.begin(), robots_.end(), [](const Robot& r) { return r.active; }));
}

bool Coordinator::finished() const {
  if (trips_planned_ < static_cast<int64_t>(graph_.trips.size())) return false;
  return std::all_of(robots_.begin(), robots_.end(), [&](const Robot& r) {
    return r.free_from <= now_ && r.parked_on == kNobody && !r.next;
  });
}

void Coordinator::push_ready(int32_t task) {
  // The layer of the task's next trip (the max-heap takes the largest key):
  // on Giza, whose plan only adds, one robot's trips are 9 % shorter
  // (6343 -> 5810 ticks) than with urgency alone.
  int32_t layer = 0;
  if (options_.layered) {
    const planner::Trip& t = graph_.trips[graph_.tasks[task].first_trip + tasks_[task].next_trip];
    layer = t.op == Op::Add ? -t.height : t.height;
  }
  ready_.emplace(layer, graph_.tasks[task].priority, -task);
}

TripRequest Coordinator::request(int32_t robot, int32_t task) const {
  const planner::Trip& trip = graph_.trips[graph_.tasks[task].first_trip + tasks_[task].next_trip];
  return TripRequest{robot, trip.op, trip.cell, now_};
}

PlannedTrip Coordinator::plan_for(int32_t robot, int32_t task) const {
  auto planned = plan_trip(table_, request(robot, task), options_.max_expansions);
  if (!planned)
    throw std::logic_error("coordinator: no legal trip even on the quiet grid; is the plan legal?");
  return *planned;
}

namespace {
// Cells `leader` can walk to from `cell` on the heights at `time`, from 2
// to `max_steps` moves away, nearest first, each as the path to it.
std::vector<std::vector<int32_t>> retreats(const Reservations& table, int32_t cell, int64_t time,
                                           int32_t max_steps, size_t max_count) {
  const Grid& g = table.grid();
  std::vector<int32_t> parent(static_cast<size_t>(g.cells()), kNobody - 1);
  std::vector<int32_t> steps(static_cast<size_t>(g.cells()), 0);
  std::vector<int32_t> queue{cell};
  parent[cell] = kNobody;
  std::vector<std::vector<int32_t>> out;
  int32_t nb[4];
  for (size_t q = 0; q < queue.size() && out.size() < max_count; ++q) {
    const int32_t c = queue[q];
    if (steps[c] >= 2) {
      std::vector<int32_t>& path = out.emplace_back();
      for (int32_t x = c; x != cell; x = parent[x]) path.push_back(x);
      std::reverse(path.begin(), path.end());
    }
    if (steps[c] == max_steps) continue;
    for (int i = 0, k = g.neighbours(c, nb); i < k; ++i) {
      const int32_t y = nb[i];
      if (parent[y] != kNobody - 1 || std::abs(table.height(y, time) - table.height(c, time)) > 1)
        continue;
      parent[y] = c;
      steps[y] = steps[c] + 1;
      queue.push_back(y);
    }
  }
  return out;
}

// Reserves `robot` walking `path` from `cell`, one move per tick from
// `time` on, if every step is free of others and legal on the heights then.
bool reserve_walk(Reservations& table, int32_t robot, int32_t cell,
                  const std::vector<int32_t>& path, int64_t time) {
  int32_t at = cell;
  for (size_t i = 0; i < path.size(); ++i) {
    const int64_t t = time + static_cast<int64_t>(i);
    const int32_t to = path[i];
    const int32_t there = table.occupant(to, t + 1);
    const int32_t swapper = table.occupant(to, t);
    if ((there != kNobody && there != robot) || table.acted_around(to, t + 1) ||
        (swapper != kNobody && swapper != robot && table.occupant(at, t + 1) == swapper) ||
        std::abs(table.height(to, t) - table.height(at, t)) > 1)
      return false;
    at = to;
  }
  for (size_t i = 0; i < path.size(); ++i)
    table.reserve_position(robot, path[i], time + static_cast<int64_t>(i) + 1);
  return true;
}
}  // namespace

const std::vector<char>& Coordinator::cells_of(const PlannedTrip& trip) {
  scratch_cells_.assign(static_cast<size_t>(table_.grid().cells()), 0);
  for (const ScheduleEvent& e : trip.events)
    if (e.action == RobotAction::Enter || e.action == RobotAction::Move) scratch_cells_[e.cell] = 1;
  return scratch_cells_;
}

bool Coordinator::try_convoy(int32_t robot, int32_t task, PlannedTrip& trip) {
  // Only a trip that waits for others can gain.
  if (trip.end - now_ - static_cast<int64_t>(trip.events.size()) < options_.convoy_min_wait)
    return false;
  // Leaders: robots out on a trip whose way back crosses a cell of this
  // trip (the later trip was planned around them, so those are the ones in
  // its way), latest back first.
  const std::vector<char>& on_trip = cells_of(trip);
  std::vector<int32_t> leaders;
  for (int32_t k = 0; k < robots_ever(); ++k) {
    const Robot& r = robots_[k];
    if (k == robot || !r.active || r.parked_on != kNobody || r.free_from <= now_ ||
        r.act_tick < 0 || r.events.empty() || r.next)
      continue;
    const int64_t hold = std::max(now_, r.act_tick + 1);
    if (std::any_of(r.events.begin(), r.events.end(), [&](const ScheduleEvent& e) {
          return e.tick > hold && e.action == RobotAction::Move && on_trip[e.cell];
        }))
      leaders.push_back(k);
  }
  std::sort(leaders.begin(), leaders.end(),
            [&](int32_t a, int32_t b) { return robots_[a].free_from > robots_[b].free_from; });
  std::vector<int32_t> all_leaders = leaders;
  if (static_cast<int32_t>(leaders.size()) > convoy_tries_left_)
    leaders.resize(static_cast<size_t>(std::max(convoy_tries_left_, 0)));
  const TripRequest req = request(robot, task);
  bool tried_one = false;
  for (int32_t leader : leaders) {
    --convoy_tries_left_;
    Robot& l = robots_[leader];
    // The leader holds where it is once it has acted, instead of walking
    // back at once: its events from `hold` on are its way back.
    const int64_t hold = std::max(now_, l.act_tick + 1);
    const int32_t cell = cell_at(leader, hold);
    if (cell == kNobody) continue;  // acted from outside, or already back
    tried_one = true;
    // It is on `cell` at time `hold` in any case; later is open. With its
    // way back gone altogether, does the trip gain? If not, holding the
    // leader anywhere cannot help either.
    const int64_t must_end_before = trip.end - options_.convoy_min_gain + 1;
    table_.ghost(leader, hold + 1);
    const auto free_run = plan_trip(table_, req, options_.convoy_max_expansions, must_end_before);
    table_.unghost();
    if (!free_run) continue;
    Reservations released = table_;
    released.release(leader, hold + 1);
    // Nor can it help if the leader, even alone, could not be back soon
    // enough to make up for the most the trip can gain.
    const TripRequest way_back{leader, Op::Add, cell, hold, cell};
    if (!plan_trip(released, way_back, options_.convoy_max_expansions,
                   l.free_from + (trip.end - free_run->end) + 1))
      continue;
    // Where the new trip leaves the leader room: its cell, or a neighbour
    // it can step to (the way back is planned from its cell in any case).
    int32_t room[5];
    int rooms = 0;
    room[rooms++] = cell;
    int32_t nb[4];
    for (int i = 0, k = table_.grid().neighbours(cell, nb); i < k; ++i) room[rooms++] = nb[i];
    std::optional<PlannedTrip> mine, back;
    Reservations joint = released;
    auto uses = [](const PlannedTrip& t, int32_t c) {
      return std::any_of(t.events.begin(), t.events.end(), [&](const ScheduleEvent& e) {
        return e.action != RobotAction::Exit && e.cell == c;
      });
    };
    for (int i = 0; i < rooms && !back; ++i) {
      if (i > 0) joint = released;
      joint.park(leader, room[i]);
      // A trip that never comes to the leader's room stays the best one.
      mine = uses(*free_run, room[i])
                 ? plan_trip(joint, req, options_.convoy_max_expansions, must_end_before)
                 : free_run;
      if (!mine) continue;
      reserve_trip(joint, robot, *mine, now_);
      joint.unpark(room[i]);
      back = plan_trip(joint, way_back, options_.convoy_max_expansions,
                       l.free_from + (trip.end - mine->end) + 1);
      if (!back) continue;
      reserve_trip(joint, leader, *back, hold, cell);
      if (joint.first_stranding(now_)) back.reset();
    }
    if (!back) {
      // Where no neighbour will do, the leader retreats (see try_retreat).
      if (try_retreat(robot, req, trip, {Leader{leader, hold, cell}}, std::move(released)))
        return true;
      continue;
    }
    table_ = std::move(joint);
    revise_way_back(leader, hold, *back);
    stats_.convoys++;
    stats_.expansions += mine->expansions + back->expansions;
    trip = std::move(*mine);
    return true;
  }
  // A robot right behind two others up a spiral needs both out of its way:
  // the two that act last (the chain's last two steps) retreat together.
  if (options_.convoy_pairs && tried_one && all_leaders.size() >= 2) {
    std::partial_sort(
        all_leaders.begin(), all_leaders.begin() + 2, all_leaders.end(),
        [&](int32_t a, int32_t b) { return robots_[a].act_tick > robots_[b].act_tick; });
    std::vector<Leader> pair;
    for (int i = 0; i < 2; ++i) {
      const int32_t k = all_leaders[static_cast<size_t>(i)];
      const int64_t hold = std::max(now_, robots_[k].act_tick + 1);
      const int32_t cell = cell_at(k, hold);
      if (cell == kNobody) return false;
      pair.push_back(Leader{k, hold, cell});
    }
    // Standing on the nearer one's block, the trip acts 2 ticks after it at
    // the soonest; only a trip that waits well beyond that can gain.
    if (trip.action_tick - (robots_[pair[0].robot].act_tick + 2) < options_.convoy_min_gain)
      return false;
    // With both gone from their holds on, would the trip gain at all?
    for (const Leader& l : pair) table_.ghost(l.robot, l.hold + 1);
    const bool gains = plan_trip(table_, req, options_.convoy_max_expansions,
                                 trip.end - options_.convoy_min_gain + 1)
                           .has_value();
    table_.unghost();
    if (!gains) return false;
    Reservations released = table_;
    for (const Leader& l : pair) released.release(l.robot, l.hold + 1);
    return try_retreat(robot, req, trip, pair, std::move(released));
  }
  return false;
}

bool Coordinator::try_overtake(int32_t robot, int32_t task, PlannedTrip& trip) {
  // Only a trip that waits for others can gain.
  if (trip.end - now_ - static_cast<int64_t>(trip.events.size()) < options_.convoy_min_wait)
    return false;
  const Grid& g = table_.grid();
  const TripRequest req = request(robot, task);
  const int32_t target = req.cell;
  const std::vector<char>& on_trip = cells_of(trip);
  // The others: robots still in the reservoir whose trips cross this one
  // and act near its target (a chain's last blocks before this one's), the
  // latest to act first.
  struct Other {
    int32_t robot;
    Op op;
    int32_t cell;   // of its block action
    int32_t stand;  // where it acts from, or kNobody from the reservoir side
  };
  std::vector<Other> others;
  for (int32_t k = 0; k < robots_ever(); ++k) {
    const Robot& r = robots_[k];
    if (k == robot || !r.active || r.parked_on != kNobody || r.act_tick < now_ || r.next ||
        r.events.empty() || r.events.front().action != RobotAction::Enter ||
        r.events.front().tick < now_)
      continue;
    const auto act = std::find_if(r.events.begin(), r.events.end(),
                                  [](const ScheduleEvent& e) { return is_block_action(e.action); });
    if (std::abs(g.row(act->cell) - g.row(target)) + std::abs(g.col(act->cell) - g.col(target)) >
            kOvertakeReach ||
        std::none_of(r.events.begin(), r.events.end(), [&](const ScheduleEvent& e) {
          return e.action == RobotAction::Move && on_trip[e.cell];
        }))
      continue;
    others.push_back(Other{k, act->action == RobotAction::Place ? Op::Add : Op::Remove, act->cell,
                           cell_at(k, r.act_tick + 1)});
  }
  std::sort(others.begin(), others.end(), [&](const Other& a, const Other& b) {
    return robots_[a.robot].act_tick > robots_[b.robot].act_tick;
  });
  const int64_t must_end_before = trip.end - options_.convoy_min_gain + 1;
  const size_t most = std::min(others.size(), static_cast<size_t>(options_.overtake_group));
  // Holds others[i]'s cell to act from, at its tick and the tick after,
  // for it in `table`, if nobody else is promised it then.
  auto hold_stand = [&](Reservations& table, size_t i, int64_t tick) {
    const Other& o = others[i];
    if (o.stand == kNobody) return true;
    for (int64_t t = tick; t <= tick + 1; ++t) {
      const int32_t there = table.occupant(o.stand, t);
      if (there != kNobody && there != o.robot) return false;
      if (there == kNobody) table.reserve_position(o.robot, o.stand, t);
    }
    return true;
  };
  for (size_t n = 1; n <= most && overtake_tries_left_ > 0; ++n) {
    --overtake_tries_left_;
    // With their walks gone and their blocks kept, would the trip gain?
    // Blocks that come later cannot make it sooner either. Half the effort
    // finds the same overtakes on Table 2 and saves a third of their time
    // on disney_hall with 32 robots.
    for (size_t i = 0; i < n; ++i) table_.ghost(others[i].robot, now_);
    const bool gains =
        plan_trip(table_, req, options_.convoy_max_expansions / 2, must_end_before).has_value();
    table_.unghost();
    if (!gains) continue;
    Reservations joint = table_;
    for (size_t i = 0; i < n; ++i) joint.release(others[i].robot, now_);
    // Their blocks may all come a little later, for the trip to get ahead
    // of them, if nothing planned uses their cells after them.
    bool movable = true;
    for (size_t i = 0; i < n; ++i)
      movable = movable && joint.last_use(others[i].cell) == robots_[others[i].robot].act_tick;
    for (int64_t d = 0; d <= (movable ? options_.overtake_delay : 0); d += 2) {
      auto tick_of = [&](size_t i) { return robots_[others[i].robot].act_tick + d; };
      if (d > 0)  // the table holds the blocks 2 ticks sooner
        for (size_t i = n; i-- > 0;) {
          joint.withdraw_last_action(others[i].cell, tick_of(i) - 2);
          joint.reserve_action(others[i].cell, tick_of(i), others[i].op == Op::Add ? 1 : -1);
        }
      // The trip leaves each the cell it acts from, then.
      bool room = true;
      for (size_t i = 0; i < n && room; ++i) room = hold_stand(joint, i, tick_of(i));
      std::optional<PlannedTrip> mine;
      if (room) mine = plan_trip(joint, req, options_.convoy_max_expansions, must_end_before);
      for (size_t i = 0; i < n; ++i) joint.release(others[i].robot, now_);
      if (!mine) continue;
      reserve_trip(joint, robot, *mine, now_);
      // Then each of them again, the deepest first, with what is left of
      // the gain (together they are back no later than before, in sum), and
      // the cells the later ones act from held for them until their turn.
      for (size_t i = 1; i < n && room; ++i) room = hold_stand(joint, i, tick_of(i));
      int64_t slack = trip.end - mine->end;
      std::vector<PlannedTrip> again;
      for (size_t i = 0; i < n && room; ++i) {
        const Robot& r = robots_[others[i].robot];
        TripRequest q{others[i].robot, others[i].op, others[i].cell, now_};
        q.act_at = tick_of(i);
        joint.release(others[i].robot, now_);
        auto t = plan_trip(joint, q, options_.convoy_max_expansions, r.free_from + slack + 1);
        if (!t) break;
        slack -= t->end - r.free_from;
        reserve_trip(joint, others[i].robot, *t, now_, kNobody, true);
        again.push_back(std::move(*t));
      }
      if (again.size() == n && !joint.first_stranding(now_)) {
        table_ = std::move(joint);
        for (size_t i = 0; i < n; ++i) {
          Robot& o = robots_[others[i].robot];
          o.events.assign(again[i].events.begin(), again[i].events.end());
          o.events_all = again[i].events;
          o.free_from = again[i].end;
          o.act_tick = tick_of(i);
          action_tick_[o.trip] = o.act_tick;
          stats_.expansions += again[i].expansions;
        }
        stats_.overtakes++;
        stats_.expansions += mine->expansions;
        trip = std::move(*mine);
        return true;
      }
      // Undo this try: the others' walks and the trip, then its block.
      for (size_t i = 0; i < n; ++i) joint.release(others[i].robot, now_);
      joint.release(robot, now_);
      joint.withdraw_last_action(req.cell, mine->action_tick);
    }
  }
  return false;
}

int32_t Coordinator::cell_at(int32_t robot, int64_t time) const {
  int32_t cell = kNobody;  // trips with an action start in the reservoir
  for (const ScheduleEvent& e : robots_[robot].events_all) {
    if (e.tick >= time) break;
    if (e.action == RobotAction::Enter || e.action == RobotAction::Move) cell = e.cell;
    if (e.action == RobotAction::Exit) cell = kNobody;
  }
  return cell;
}

void Coordinator::revise_way_back(int32_t leader, int64_t hold, const PlannedTrip& back) {
  Robot& l = robots_[leader];
  while (!l.events.empty() && l.events.back().tick >= hold) l.events.pop_back();
  while (!l.events_all.empty() && l.events_all.back().tick >= hold) l.events_all.pop_back();
  l.events.insert(l.events.end(), back.events.begin(), back.events.end());
  l.events_all.insert(l.events_all.end(), back.events.begin(), back.events.end());
  l.free_from = back.end;
}

bool Coordinator::try_retreat(int32_t robot, const TripRequest& req, PlannedTrip& trip,
                              const std::vector<Leader>& leaders, Reservations released) {
  const size_t n = leaders.size();
  const int64_t must_end_before = trip.end - options_.convoy_min_gain + 1;
  int64_t budget = trip.end;  // the return times may sum to no more than now
  for (const Leader& l : leaders) budget += robots_[l.robot].free_from;
  // Where each can wait: the one nearest the trip tries the nearest cells
  // first; the deeper ones the farthest, to leave room in between.
  std::vector<std::vector<std::vector<int32_t>>> rooms(n);
  for (size_t i = 0; i < n; ++i) {
    rooms[i] = retreats(released, leaders[i].cell, leaders[i].hold, options_.convoy_retreat_steps,
                        kRetreats);
    if (i > 0) std::reverse(rooms[i].begin(), rooms[i].end());
    if (n > 1 && rooms[i].size() > kRetreats / 2) rooms[i].resize(kRetreats / 2);
    if (rooms[i].empty()) return false;
  }
  std::vector<size_t> pick(n, 0);  // an odometer over every choice of rooms
  for (bool more = true; more;) {
    Reservations joint = released;
    bool walked = true;
    for (size_t i = n; i-- > 0 && walked;) {  // the deepest first
      const Leader& l = leaders[i];
      const std::vector<int32_t>& path = rooms[i][pick[i]];
      walked = reserve_walk(joint, l.robot, l.cell, path, l.hold);
      if (walked) joint.park(l.robot, path.back());
    }
    std::optional<PlannedTrip> mine;
    if (walked) mine = plan_trip(joint, req, options_.convoy_max_expansions, must_end_before);
    std::vector<PlannedTrip> backs;
    if (mine) {
      reserve_trip(joint, robot, *mine, now_);
      int64_t spent = mine->end;
      for (size_t i = 0; i < n; ++i) {  // the nearest first: it is the first out
        const Leader& l = leaders[i];
        const std::vector<int32_t>& path = rooms[i][pick[i]];
        const int64_t arrive = l.hold + static_cast<int64_t>(path.size());
        int64_t others = 0;  // the least the ones still waiting can take
        for (size_t k = i + 1; k < n; ++k)
          others += leaders[k].hold + static_cast<int64_t>(rooms[k][pick[k]].size()) + 1;
        joint.unpark(path.back());
        auto back =
            plan_trip(joint, TripRequest{l.robot, Op::Add, path.back(), arrive, path.back()},
                      options_.convoy_max_expansions, budget - spent - others + 1);
        if (!back) break;
        std::vector<ScheduleEvent> walk;
        for (size_t j = 0; j < path.size(); ++j)
          walk.push_back(
              ScheduleEvent{l.hold + static_cast<int64_t>(j), l.robot, RobotAction::Move, path[j]});
        back->events.insert(back->events.begin(), walk.begin(), walk.end());
        reserve_trip(joint, l.robot, *back, l.hold, l.cell);
        spent += back->end;
        backs.push_back(std::move(*back));
      }
    }
    if (backs.size() == n && !joint.first_stranding(now_)) {
      table_ = std::move(joint);
      for (size_t i = 0; i < n; ++i) {
        revise_way_back(leaders[i].robot, leaders[i].hold, backs[i]);
        stats_.expansions += backs[i].expansions;
      }
      stats_.convoys++;
      stats_.retreats += static_cast<int64_t>(n);
      if (n > 1) stats_.pair_retreats++;
      stats_.expansions += mine->expansions;
      trip = std::move(*mine);
      return true;
    }
    size_t d = 0;  // next choice
    while (d < n && ++pick[d] == rooms[d].size()) pick[d++] = 0;
    more = d < n;
  }
  return false;
}

void Coordinator::commit(int32_t robot, int32_t task, PlannedTrip planned) {
  TripRequest req = request(robot, task);
  // From here on every promised trip is over: a trip that starts then walks
  // on heights that stay, but for its own block, and strands nobody.
  const int64_t quiet = table_.quiet_from();
  for (int64_t delay = kRestartSafeDelay;; delay *= 2) {
    reserve_trip(table_, robot, planned, now_);
    if (planned.events.front().tick >= quiet || !table_.first_stranding(now_)) break;
    // Take it back and start it later, when more of what it stands on is
    // built, at the latest on the quiet grid.
    table_.release(robot, now_);
    table_.withdraw_last_action(req.cell, planned.action_tick);
    stats_.restart_safe_delays++;
    req.earliest = std::min(now_ + delay, quiet);
    auto later = plan_trip(table_, req, options_.max_expansions);
    if (!later)
      throw std::logic_error(
          "coordinator: no legal trip even on the quiet grid; is the plan legal?");
    stats_.expansions += later->expansions;
    planned = std::move(*later);
  }
  record(robot, task, planned);
}

void Coordinator::record(int32_t robot, int32_t task, const PlannedTrip& planned) {
  const int64_t trip = graph_.tasks[task].first_trip + tasks_[task].next_trip;
  install(robot, task, trip, planned);
  if (promise(task, planned)) robots_[robot].task = -1;
}

void Coordinator::install(int32_t robot, int32_t task, int64_t trip, const PlannedTrip& planned) {
  Robot& r = robots_[robot];
  r.task = task;
  r.events.assign(planned.events.begin(), planned.events.end());
  r.events_all = planned.events;
  r.act_tick = planned.action_tick;
  r.trip = trip;
  r.free_from = planned.end;
}

bool Coordinator::promise(int32_t task, const PlannedTrip& planned) {
  stats_.trips++;
  if (planned.waited_for_quiet) stats_.quiet_waits++;
  ++trips_planned_;
  TaskState& ts = tasks_[task];
  action_tick_[graph_.tasks[task].first_trip + ts.next_trip] = planned.action_tick;
  if (++ts.next_trip < graph_.tasks[task].trip_count) return false;
  // The whole task is promised: its successors may now be planned against it.
  for (int32_t s : graph_.successors_of(task))
    // A train promises a chain's later tasks first (see try_train).
    if (--tasks_[s].waiting_for == 0 && tasks_[s].next_trip < graph_.tasks[s].trip_count)
      push_ready(s);
  return true;
}

void Coordinator::assign(int32_t robot) {
  Robot& r = robots_[robot];
  if (r.task >= 0) {
    const PlannedTrip trip = plan_for(robot, r.task);
    stats_.expansions += trip.expansions;
    commit(robot, r.task, trip);
    return;
  }
  // Try the few most urgent ready tasks and take the one whose trip ends
  // first: a robot should not queue behind a busy cell while other urgent
  // work could start now. Ties go to the more urgent task.
  std::vector<int32_t> candidates;
  while (!ready_.empty() && static_cast<int32_t>(candidates.size()) < options_.candidates) {
    candidates.push_back(-std::get<2>(ready_.top()));
    ready_.pop();
  }
  if (candidates.empty()) {
    stats_.idle_ticks++;
    return;
  }
  // The trip that ends first wins, ties going to the more urgent task.
  // Candidates are searched shortest conceivable trip first, so that the
  // best is likely found first and bounds the searches of the others: a
  // search only looks for a trip that would win, stops once none can, and
  // is not even set up (its bounds cost a breadth-first search of the
  // grid) if the shortest conceivable trip could not. Each search finds the
  // same trip as without a bound, so the choice is the same in any order.
  auto min_ticks = [&](size_t i) {
    return graph_.trips[graph_.tasks[candidates[i]].first_trip + tasks_[candidates[i]].next_trip]
        .min_ticks;
  };
  std::vector<size_t> order(candidates.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return min_ticks(a) < min_ticks(b); });
  size_t best = order[0];
  PlannedTrip best_trip = plan_for(robot, candidates[best]);
  stats_.expansions += best_trip.expansions;
  for (size_t j = 1; j < order.size(); ++j) {
    const size_t i = order[j];
    // A more urgent task wins a tie too.
    const int64_t bound = best_trip.end + (i < best ? 1 : 0);
    if (now_ + min_ticks(i) >= bound) continue;
    auto trip = plan_trip(table_, request(robot, candidates[i]), options_.max_expansions, bound);
    if (trip) {
      stats_.expansions += trip->expansions;
      best = i;
      best_trip = std::move(*trip);
    }
  }
  const int32_t task = candidates[best];
  for (size_t i = 0; i < candidates.size(); ++i)
    if (i != best) push_ready(candidates[i]);
  if (options_.trains && static_cast<int32_t>(ready_.size()) <= options_.overtake_ready &&
      try_train(robot, task, best_trip))
    return;
  if (options_.overtakes && overtake_tries_left_ > 0 &&
      static_cast<int32_t>(ready_.size()) <= options_.overtake_ready &&
      try_overtake(robot, task, best_trip)) {
    record(robot, task, best_trip);  // try_overtake has reserved it
    return;
  }
  if (convoy_tries_left_ > 0 && try_convoy(robot, task, best_trip)) {
    record(robot, task, best_trip);  // try_convoy has reserved it
    return;
  }
  commit(robot, task, best_trip);
}

std::vector<ScheduleEvent> Coordinator::step() {
  convoy_tries_left_ = options_.convoy_leaders;
  overtake_tries_left_ = options_.overtake_group;
  evacuate_parked();
  // A train's trip waits for its robot's current trip to end (try_train).
  for (int32_t k = 0; k < robots_ever(); ++k) {
    Robot& r = robots_[k];
    if (r.next && r.free_from <= now_) {
      const Pending p = std::move(*r.next);
      r.next.reset();
      install(k, p.task, p.trip, p.planned);
      r.task = -1;
    }
  }
  // No new work while someone is still stuck on the grid: the fallback of
  // every trip, the quiet grid, needs everyone else off it.
  const bool all_out = std::none_of(robots_.begin(), robots_.end(),
                                    [](const Robot& r) { return r.parked_on != kNobody; });
  for (int32_t k = 0; k < robots_ever() && all_out; ++k) {
    Robot& r = robots_[k];
    if (!r.active || r.free_from > now_) continue;
    if (r.leaving) {
      r.active = false;
      if (r.task >= 0) {  // the rest of its task goes to whoever is free next
        push_ready(r.task);
        r.task = -1;
        stats_.reassignments++;
      }
      continue;
    }
    assign(k);
  }
  std::vector<ScheduleEvent> out;
  for (Robot& r : robots_) {
    if (r.events.empty() || r.events.front().tick != now_) continue;
    const ScheduleEvent e = r.events.front();
    r.events.pop_front();
    if (e.action == RobotAction::Place) heights_.data()[e.cell] += 1;
    if (e.action == RobotAction::Remove) heights_.data()[e.cell] -= 1;
    out.push_back(e);
  }
  ++now_;
  if (now_ % kForgetEvery == 0) table_.forget_before(now_ - 1);
  return out;
}

}  // namespace termes::coordinator
