// The coordinator core and the simulator, judged by the independent
// schedule checker: every schedule legal, every block placed once, no
// deadlock, and departures that lose nothing.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "support/Matrices.hpp"
#include "termes/coordinator/Build.hpp"
#include "termes/coordinator/Reservations.hpp"
#include "termes/coordinator/TripPlanner.hpp"
#include "termes/core/InputError.hpp"
#include "termes/core/RandomStructure.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/Reconfiguration.hpp"
#include "termes/planner/TaskGraph.hpp"
#include "termes/sim/PlanChecker.hpp"
#include "termes/sim/RestartSafety.hpp"
#include "termes/sim/ScheduleChecker.hpp"
#include "termes/sim/Simulator.hpp"
#include "termes/sim/WorldModel.hpp"
#include "termes/sim/WorldRules.hpp"

namespace termes {
namespace {

using Kind = sim::TeamChange::Kind;

// Each plan action's tick and robot in the schedule. Actions are matched
// to the schedule's block events cell by cell, since each cell's actions
// happen in plan order.
struct Acted {
  int64_t tick = -1;
  int32_t robot = -1;
};
std::vector<Acted> acted(const Plan& plan, const Schedule& schedule) {
  std::vector<std::vector<Acted>> on_cell(plan.workspace.cells());
  for (const ScheduleEvent& e : schedule.events)
    if (e.action == RobotAction::Place || e.action == RobotAction::Remove)
      on_cell[e.cell].push_back({e.tick, e.robot});
  std::vector<size_t> seen(plan.workspace.cells(), 0);
  std::vector<Acted> act(plan.actions.size());
  for (size_t i = 0; i < plan.actions.size(); ++i) {
    const int32_t c = plan.actions[i].cell;
    if (seen[c] < on_cell[c].size()) act[i] = on_cell[c][seen[c]++];
  }
  return act;
}

// The first trip of the schedule shorter than its bound (Trip::min_in,
// min_out, min_ticks), or "" if none.
std::string trip_bound_violation(const Plan& plan, const planner::TaskGraph& g,
                                 const Schedule& schedule) {
  const std::vector<Acted> act = acted(plan, schedule);
  // Each robot's enter and exit ticks, in order.
  std::vector<std::vector<int64_t>> enters(schedule.robots), exits(schedule.robots);
  for (const ScheduleEvent& e : schedule.events) {
    if (e.action == RobotAction::Enter) enters[e.robot].push_back(e.tick);
    if (e.action == RobotAction::Exit) exits[e.robot].push_back(e.tick);
  }
  for (const planner::Trip& t : g.trips) {
    const int64_t ta = act[t.action].tick;
    const int32_t k = act[t.action].robot;
    if (k < 0) return fmt::format("action {} not in the schedule", t.action);
    const auto& en = enters[k];
    const auto& ex = exits[k];
    // On the grid if its last enter before the act is after its last exit.
    const auto ei = std::upper_bound(en.begin(), en.end(), ta);
    const auto xi = std::upper_bound(ex.begin(), ex.end(), ta);
    const bool on_grid = ei != en.begin() && (xi == ex.begin() || *std::prev(ei) > *std::prev(xi));
    const int64_t in = on_grid ? ta - *std::prev(ei) : 0;
    const int64_t out = on_grid ? (xi == ex.end() ? -1 : *xi - ta) : 0;
    if (in < t.min_in || out < t.min_out || in + 1 + out < t.min_ticks)
      return fmt::format("action {}: in {} out {} against bounds {} {} {}", t.action, in, out,
                         t.min_in, t.min_out, t.min_ticks);
  }
  return "";
}

// Simulates, checks, and returns the result; fails the test on any illegality.
sim::SimResult run_checked(const Plan& plan, sim::SimOptions opts, const std::string& what) {
  sim::SimResult r = sim::simulate(plan, opts);
  const auto check = sim::check_schedule(r.schedule);
  EXPECT_TRUE(check.ok()) << what << ": " << check.message();
  EXPECT_EQ(check.makespan, r.schedule.makespan) << what;
  EXPECT_EQ(check.operations, plan.operations()) << what << ": a block lost or doubled";
  EXPECT_GE(r.schedule.makespan, r.lower_bound) << what << ": the lower bound is not one";
  if (const auto s = sim::first_stranding(r.schedule))
    ADD_FAILURE() << what << ": a restart at tick " << s->tick << " would strand robot " << s->robot
                  << " on cell " << s->cell << " at height " << s->height;
  if (r.resumptions == 0) {
    EXPECT_EQ(trip_bound_violation(plan, planner::build_task_graph(plan, opts.tasks), r.schedule),
              "")
        << what << ": a trip beat its bound";
  }
  return r;
}

class RandomTeams : public ::testing::TestWithParam<int32_t> {};

TEST_P(RandomTeams, EveryScheduleIsLegalAndBuildsTheTarget) {
  const int32_t robots = GetParam();
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    const HeightMap input = random_structure(6, 6, 4, 0.1 * double(seed % 8), seed);
    const Plan plan = planner::make_plan(input);
    for (int32_t grain : {1, 4}) {
      sim::SimOptions opts{.robots = robots, .order = sim::TaskOrder::Urgency};
      opts.tasks.max_trips_per_task = grain;
      run_checked(plan, opts, "seed " + std::to_string(seed) + " grain " + std::to_string(grain));
    }
    // Whichever order TaskOrder::Faster keeps, its schedule must be legal.
    run_checked(plan, {.robots = robots, .order = sim::TaskOrder::Layers},
                "seed " + std::to_string(seed) + " in layers");
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, RandomTeams, ::testing::Values(1, 2, 3, 5, 8));

TEST(Coordinator, OneRobotIsNoSlowerThanThePlansOwnWalks) {
  for (const char* name : {"eiffel.txt", "taj_mahal.txt", "giza.txt"}) {
    const HeightMap input =
        read_structure((std::filesystem::path(TERMES_DATA_DIR) / name).string());
    const Plan plan = planner::make_plan(input);
    const auto r = run_checked(plan, {.robots = 1}, name);
    EXPECT_LE(r.schedule.makespan, r.plan_ticks) << name;
  }
}

TEST(Coordinator, TheFasterOrderKeepsTheShortestOfThePortfolio) {
  const HeightMap input =
      read_structure((std::filesystem::path(TERMES_DATA_DIR) / "giza.txt").string());
  const Plan plan = planner::make_plan(input);
  const auto urgency =
      run_checked(plan, {.robots = 8, .order = sim::TaskOrder::Urgency}, "giza urgency");
  const auto layers = run_checked(plan, {.robots = 8, .order = sim::TaskOrder::Layers}, "layers");
  sim::SimOptions single{.robots = 8, .order = sim::TaskOrder::Urgency};
  single.coordinator.candidates = 1;
  const auto urgency1 = run_checked(plan, single, "urgency, one candidate");
  single.order = sim::TaskOrder::Layers;
  const auto layers1 = run_checked(plan, single, "layers, one candidate");
  const auto faster = run_checked(plan, {.robots = 8, .order = sim::TaskOrder::Faster}, "faster");
  EXPECT_EQ(urgency.order, sim::TaskOrder::Urgency);
  EXPECT_EQ(layers.order, sim::TaskOrder::Layers);
  EXPECT_EQ(layers1.candidates, 1);
  const std::vector<const sim::SimResult*> all = {&urgency, &layers, &urgency1, &layers1};
  const auto* best = *std::min_element(all.begin(), all.end(), [](const auto* a, const auto* b) {
    return a->schedule.makespan < b->schedule.makespan;
  });
  EXPECT_EQ(faster.schedule.makespan, best->schedule.makespan);
  EXPECT_EQ(faster.order, best->order);
  EXPECT_EQ(faster.candidates, best->candidates);
  // The policies really differ here: Giza's rmst plan only adds.
  EXPECT_NE(urgency.schedule.makespan, layers.schedule.makespan);
  EXPECT_NE(urgency.schedule.makespan, urgency1.schedule.makespan);
}

TEST(Coordinator, MoreRobotsFinishSoonerOnAWideStructure) {
  const HeightMap input =
      read_structure((std::filesystem::path(TERMES_DATA_DIR) / "giza.txt").string());
  const Plan plan = planner::make_plan(input);
  const auto one = run_checked(plan, {.robots = 1}, "giza K=1");
  const auto four = run_checked(plan, {.robots = 4}, "giza K=4");
  EXPECT_LT(four.schedule.makespan * 2, one.schedule.makespan);
}

TEST(Coordinator, RobotsLeavingMidRunLoseNoBlock) {
  const Plan plan = planner::make_plan(random_structure(7, 7, 5, 0.3, 42));
  for (int32_t grain : {1, 6}) {
    sim::SimOptions opts{.robots = 4};
    opts.tasks.max_trips_per_task = grain;
    opts.changes = {{40, Kind::Leave, 0}, {90, Kind::Leave, 2}, {150, Kind::Leave, 1}};
    const auto r = run_checked(plan, opts, "departures, grain " + std::to_string(grain));
    // The robots that left did no work after leaving.
    int64_t last_tick_of_0 = -1;
    for (const auto& e : r.schedule.events)
      if (e.robot == 0) last_tick_of_0 = e.tick;
    EXPECT_GE(r.schedule.makespan, 150);
    if (grain > 1) {
      EXPECT_GT(r.stats.reassignments, 0);
    }
    // Robot 0 left at tick 40: it finished its trip then, and nothing more.
    EXPECT_LT(last_tick_of_0, 40 + r.plan_ticks);
  }
}

TEST(Coordinator, RobotsJoiningMidRunTakeWork) {
  const Plan plan = planner::make_plan(random_structure(7, 7, 4, 0.2, 5));
  sim::SimOptions opts{.robots = 1};
  opts.changes = {{30, Kind::Join}, {60, Kind::Join}};
  const auto r = run_checked(plan, opts, "joins");
  EXPECT_EQ(r.schedule.robots, 3);
  bool late_robot_acted = false;
  for (const auto& e : r.schedule.events)
    late_robot_acted |= e.robot == 2 && (e.action == RobotAction::Place);
  EXPECT_TRUE(late_robot_acted);
}

TEST(Coordinator, EveryDepartureTickOnATinyInstance) {
  // Exhaustive over when robot 0 of two leaves: progress is always possible.
  const Plan plan = planner::make_plan(test::matrix({{2, 0}, {1, 2}}));
  const auto base = sim::simulate(plan, {.robots = 2});
  for (int64_t t = 0; t <= base.schedule.makespan; ++t) {
    sim::SimOptions opts{.robots = 2};
    opts.changes = {{t, Kind::Leave, 0}};
    run_checked(plan, opts, "robot 0 leaves at tick " + std::to_string(t));
  }
}

// Row 1 of a 3 x `cols` grid, between walls `wall` high in rows 0 and 2,
// with no blocks and no tree yet.
Plan lane_between_walls(const std::string& name, int32_t cols, int32_t wall) {
  Plan p;
  p.tree = name;
  p.workspace = Grid{3, cols};
  HeightMap start = HeightMap::Zero(3, cols);
  start.row(0).setConstant(wall);
  start.row(2).setConstant(wall);
  p.initial = start;
  p.input = start;  // the input embedded at offset 0; the target is set by the caller
  p.parent.assign(static_cast<size_t>(3 * cols), kReservoir);
  return p;
}

// A corridor one cell wide between walls too high to climb: the two ends
// are the only ways in, so robots working at both ends meet head-on.
Plan corridor_plan() {
  Plan p = lane_between_walls("corridor", 7, 3);
  const HeightMap start = *p.initial;
  auto cell = [&](int r, int c) { return p.workspace.index(r, c); };
  for (int c = 1; c <= 3; ++c) p.parent[cell(1, c)] = cell(1, c - 1);
  for (int c = 4; c <= 5; ++c) p.parent[cell(1, c)] = cell(1, c + 1);
  // Blocks go on (1,2) and (1,4) from the far side of each, so each robot
  // has to pass the middle; then they come off again from the near side.
  std::vector<int32_t> from_right{cell(1, 6), cell(1, 5), cell(1, 4), cell(1, 3)};
  std::vector<int32_t> from_left{cell(1, 0), cell(1, 1), cell(1, 2), cell(1, 3)};
  for (int i = 0; i < 3; ++i) {
    p.add_routed(Op::Add, cell(1, 2), from_right);
    p.add_routed(Op::Add, cell(1, 4), from_left);
    p.add_routed(Op::Remove, cell(1, 2), std::vector<int32_t>{cell(1, 0), cell(1, 1)});
    p.add_routed(Op::Remove, cell(1, 4), std::vector<int32_t>{cell(1, 6), cell(1, 5)});
  }
  p.add_routed(Op::Add, cell(1, 3), std::vector<int32_t>{cell(1, 0), cell(1, 1), cell(1, 2)});
  HeightMap target = start;
  target(1, 3) = 1;
  p.input = target;
  return p;
}

TEST(Coordinator, HeadOnInAOneLaneCorridorNeverDeadlocks) {
  const Plan plan = corridor_plan();
  ASSERT_TRUE(sim::check_plan(plan).ok()) << sim::check_plan(plan).message();
  for (int32_t robots : {1, 2, 3, 4, 6}) {
    const auto r = run_checked(plan, {.robots = robots}, "corridor K=" + std::to_string(robots));
    EXPECT_EQ(r.stats.trips, plan.operations());
  }
}

TEST(TripPlanner, ADeadEndLaneIsSharedWithoutMeetingHeadOn) {
  // Row 1 of a 3 x 7 grid between walls too high to climb, closed at the
  // right: (1,0) is the only way in or out.
  HeightMap h = HeightMap::Zero(3, 7);
  h.row(0).setConstant(3);
  h.row(2).setConstant(3);
  h(1, 6) = 3;
  const Grid g{3, 7};
  coordinator::Reservations table(g, h);
  // Robot 0 goes deep, to place on (1,5); robot 1, promised second, places
  // on (1,2) and must neither block robot 0's way back nor meet it.
  const auto a = coordinator::plan_trip(table, {0, Op::Add, g.index(1, 5), 0}, 100000);
  ASSERT_TRUE(a);
  coordinator::reserve_trip(table, 0, *a, 0);
  const auto b = coordinator::plan_trip(table, {1, Op::Add, g.index(1, 2), 0}, 100000);
  ASSERT_TRUE(b);
  coordinator::reserve_trip(table, 1, *b, 0);
  EXPECT_EQ(a->end, 11);  // enter, 4 moves, place, 4 moves, exit: ticks 0..10
  Schedule s;
  s.workspace = g;
  s.initial = h;
  s.target = h;
  s.target(1, 5) += 1;
  s.target(1, 2) += 1;
  s.robots = 2;
  s.events = a->events;
  s.events.insert(s.events.end(), b->events.begin(), b->events.end());
  std::stable_sort(s.events.begin(), s.events.end(), [](const auto& x, const auto& y) {
    return std::pair(x.tick, x.robot) < std::pair(y.tick, y.robot);
  });
  s.makespan = s.events.back().tick + 1;
  const auto check = sim::check_schedule(s);
  EXPECT_TRUE(check.ok()) << check.message();
  // Robot 1 places (1,2) only after robot 0 has come back past it.
  EXPECT_GT(b->action_tick, a->action_tick);
}

// The earliest time a robot can be back in the reservoir with its block
// action done, by breadth-first search over (place, acted) at every time
// step from request.earliest, straight from the world's rules and the table:
// an oracle for the safe-interval search. -1 if none by `horizon`.
int64_t earliest_return(const coordinator::Reservations& table, const coordinator::TripRequest& q,
                        int64_t horizon) {
  const Grid& g = table.grid();
  const int32_t off = g.cells(), delta = q.op == Op::Add ? 1 : -1;
  auto height = [&](int32_t c, int64_t t, bool acted) {
    return table.height(c, t) + (acted && c == q.cell ? delta : 0);
  };
  auto free_at = [&](int32_t c, int64_t t) {
    const int32_t o = table.occupant(c, t);
    return (o == coordinator::kNobody || o == q.robot) && !table.acted_around(c, t);
  };
  auto can_act = [&](int32_t stand, int64_t t) {
    const int32_t target = table.height(q.cell, t);
    return t > table.last_use(q.cell) && stand == (q.op == Op::Add ? target : target - 1) &&
           table.occupant(q.cell, t) == coordinator::kNobody &&
           table.occupant(q.cell, t + 1) == coordinator::kNobody;
  };
  std::vector<char> now(2 * (off + 1), 0);
  now[2 * off] = 1;
  for (int64_t t = q.earliest; t <= horizon; ++t) {
    if (now[2 * off + 1]) return t;
    std::vector<char> next(now.size(), 0);
    for (int32_t p = 0; p <= off; ++p)
      for (int acted = 0; acted < 2; ++acted) {
        if (!now[2 * p + acted]) continue;
        auto reach = [&](int32_t to, int a) { next[2 * to + a] = 1; };
        if (p == off) {
          reach(off, acted);
          if (!acted && g.is_boundary(q.cell) && can_act(0, t)) reach(off, 1);
          for (int32_t b = 0; b < g.cells(); ++b)
            if (g.is_boundary(b) && height(b, t, acted) <= 1 && free_at(b, t + 1)) reach(b, acted);
          continue;
        }
        const int32_t here = height(p, t, acted);
        if (free_at(p, t + 1)) {
          reach(p, acted);
          if (!acted && g.adjacent(p, q.cell) && can_act(here, t)) reach(p, 1);
        }
        if (g.is_boundary(p) && here <= 1) reach(off, acted);
        int32_t nb[4];
        for (int i = 0, k = g.neighbours(p, nb); i < k; ++i) {
          const int32_t o = table.occupant(nb[i], t);
          if (std::abs(height(nb[i], t, acted) - here) <= 1 && free_at(nb[i], t + 1) &&
              !(o != coordinator::kNobody && o != q.robot && table.occupant(p, t + 1) == o))
            reach(nb[i], acted);
        }
      }
    now.swap(next);
  }
  return -1;
}

// A block action on a random cell of a 5x5 table, that the cell's height
// allows once every promise on it is kept, for a robot setting out within
// 8 ticks.
coordinator::TripRequest random_request(const coordinator::Reservations& table, SplitMix64& rng,
                                        int32_t robot) {
  const auto cell = static_cast<int32_t>(rng.next() % 25);
  const int32_t h = table.height(cell, table.last_use(cell) + 1);
  const Op op = h > 0 && rng.next() % 2 ? Op::Remove : Op::Add;
  return {robot, op, cell, static_cast<int64_t>(rng.next() % 8)};
}

// A random 5x5 world with the trips of 8 robots promised on it, one after
// another (random_request each).
coordinator::Reservations random_promises(uint64_t seed, SplitMix64& rng) {
  coordinator::Reservations table(Grid{5, 5}, random_structure(5, 5, 3, 0.3, seed));
  for (int32_t robot = 0; robot < 8; ++robot) {
    const coordinator::TripRequest q = random_request(table, rng, robot);
    if (auto trip = coordinator::plan_trip(table, q, int64_t{1} << 30))
      coordinator::reserve_trip(table, robot, *trip, q.earliest);
  }
  return table;
}

TEST(TripPlanner, SafeIntervalTripsAreLegalAndReturnAsEarlyAsPossible) {
  // Robots promised one after another on random small worlds: every trip
  // replays legally against the table it was planned on, and comes back
  // exactly when a brute-force search over every time step says it can.
  int64_t compared = 0, waited = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const HeightMap start = random_structure(5, 5, 3, 0.3, seed);
    const Grid g{5, 5};
    coordinator::Reservations table(g, start);
    SplitMix64 rng(seed);
    for (int32_t robot = 0; robot < 12; ++robot) {
      const coordinator::TripRequest q = random_request(table, rng, robot);
      const auto trip = coordinator::plan_trip(table, q, int64_t{1} << 30);
      const int64_t horizon = table.quiet_from() + 4 * 25 + 8;
      const int64_t best = earliest_return(table, q, horizon);
      if (!trip) {  // then there is none on the grid the world settles to
        coordinator::TripRequest quiet = q;
        quiet.earliest = std::max(q.earliest, table.quiet_from());
        EXPECT_EQ(earliest_return(table, quiet, horizon), -1) << "seed " << seed;
        continue;
      }
      ASSERT_TRUE(coordinator::trip_fits(table, q, trip->events)) << "seed " << seed;
      EXPECT_EQ(trip->end, best) << "seed " << seed << " robot " << robot;
      ++compared;
      if (trip->end - q.earliest > static_cast<int64_t>(trip->events.size())) ++waited;
      // The replay is not a rubber stamp: one tick off breaks the trip.
      auto broken = trip->events;
      broken.front().tick = q.earliest - 1;
      EXPECT_FALSE(coordinator::trip_fits(table, q, broken));
      coordinator::reserve_trip(table, robot, *trip, q.earliest);
    }
  }
  EXPECT_GT(compared, 300);
  EXPECT_GT(waited, 50);  // the trips really had to wait for each other
}

TEST(TripPlanner, APromisedActionIsPlannedAgainAtItsOwnTick) {
  // A robot's trip, promised before others were planned around it, is
  // planned again (TripRequest::act_at, as an overtaken robot's is): its
  // old trip still fits, so a new one always exists, acts at the promised
  // tick, is back no later, and leaves the heights as they were.
  int64_t replanned = 0, changed = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const HeightMap start = random_structure(5, 5, 3, 0.3, seed);
    const Grid g{5, 5};
    coordinator::Reservations table(g, start);
    SplitMix64 rng(seed);
    std::vector<std::pair<coordinator::TripRequest, coordinator::PlannedTrip>> trips;
    for (int32_t robot = 0; robot < 8; ++robot) {
      const coordinator::TripRequest q = random_request(table, rng, robot);
      const auto trip = coordinator::plan_trip(table, q, int64_t{1} << 30);
      if (!trip) continue;
      coordinator::reserve_trip(table, robot, *trip, q.earliest);
      trips.emplace_back(q, *trip);
    }
    for (const auto& [q, old] : trips) {
      const int64_t horizon = table.quiet_from() + 2;
      std::vector<int32_t> before;
      for (int32_t c = 0; c < g.cells(); ++c)
        for (int64_t t = 0; t <= horizon; ++t) before.push_back(table.height(c, t));
      coordinator::Reservations again = table;
      again.release(q.robot, q.earliest);
      coordinator::TripRequest p = q;
      p.act_at = old.action_tick;
      ASSERT_TRUE(coordinator::trip_fits(again, p, old.events)) << "seed " << seed;
      const auto trip = coordinator::plan_trip(again, p, int64_t{1} << 30);
      ASSERT_TRUE(trip) << "seed " << seed << " robot " << q.robot;
      EXPECT_EQ(trip->action_tick, old.action_tick);
      EXPECT_LE(trip->end, old.end);
      EXPECT_TRUE(coordinator::trip_fits(again, p, trip->events));
      // Acting at any other tick is not the promised action.
      auto early = trip->events;
      for (auto& e : early)
        if (is_block_action(e.action)) e.tick -= 1;
      EXPECT_FALSE(coordinator::trip_fits(again, p, early));
      coordinator::reserve_trip(again, q.robot, *trip, q.earliest, coordinator::kNobody, true);
      std::vector<int32_t> after;
      for (int32_t c = 0; c < g.cells(); ++c)
        for (int64_t t = 0; t <= horizon; ++t) after.push_back(again.height(c, t));
      EXPECT_EQ(before, after) << "seed " << seed;
      ++replanned;
      changed += !std::equal(trip->events.begin(), trip->events.end(), old.events.begin(),
                             old.events.end(), [](const auto& x, const auto& y) {
                               return x.tick == y.tick && x.action == y.action && x.cell == y.cell;
                             });
    }
  }
  EXPECT_GT(replanned, 200);
  EXPECT_GT(changed, 0);  // some trips really were planned differently
}

TEST(Reservations, OnlyABlockActionNothingReliesOnIsWithdrawn) {
  const Grid g{3, 3};
  coordinator::Reservations table(g, HeightMap::Zero(3, 3));
  const int32_t c = g.index(1, 1);
  table.reserve_action(c, 5, +1);
  EXPECT_EQ(table.height(c, 6), 1);
  table.withdraw_last_action(c, 5);
  EXPECT_EQ(table.height(c, 6), 0);
  EXPECT_EQ(table.last_use(c), -1);
  table.reserve_action(c, 7, +1);   // the cell is free for it again
  table.reserve_position(0, c, 9);  // a robot stands on the block
  EXPECT_THROW(table.withdraw_last_action(c, 7), std::logic_error);
  EXPECT_THROW(table.withdraw_last_action(c, 6), std::logic_error);
  EXPECT_EQ(table.height(c, 8), 1);
}

TEST(Coordinator, ARobotResumedOnATowerWithNoWayDownIsAClearErrorBeforeAnythingMoves) {
  // A world can hold a robot where no walk leads off the grid: others took
  // the blocks it climbed. Evacuation only walks, so it used to throw
  // std::runtime_error on the first tick (found by fuzz/dds.cpp).
  const Plan plan = planner::make_plan(parse_structure("1 2\n0 1\n", "test"));
  HeightMap stranded = plan.start();
  stranded(0, 0) = 3;
  coordinator::Build build(plan, {});
  try {
    build.resume(stranded, {{0, 0}, {1, coordinator::kNobody}});
    FAIL() << "resumed with a robot that can never leave";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot 0 stands on (0, 0) at height 3 with no way off"),
              std::string::npos)
        << e.what();
  }
  // A staircase beside it along the edge is a way down: the build resumes,
  // every tick legal, and ends with the target standing and the grid empty.
  HeightMap stepped = stranded;
  stepped(0, 1) = 2;
  stepped(0, 2) = 1;
  coordinator::Build again(plan, {});
  again.resume(stepped, {{0, 0}, {1, coordinator::kNobody}});
  sim::WorldModel world(stepped);
  ASSERT_TRUE(world.place_robot(0, 0, false));
  while (!again.finished()) {
    ASSERT_LT(again.now(), 10000) << "the resumed build does not finish";
    const int64_t tick = again.now();
    const auto events = again.step();
    const auto v = world.apply_tick(tick, events);
    ASSERT_FALSE(v) << "tick " << v->tick << " robot " << v->robot << ": " << v->detail;
  }
  EXPECT_EQ(world.heights(), plan.target());
  EXPECT_TRUE(world.robots_on_grid().empty());
}

}  // namespace
}  // namespace termes

namespace termes {
namespace {

TEST(Coordinator, ARestartedCoordinatorResumesWithoutRedoingAnything) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const Plan plan = planner::make_plan(random_structure(6, 6, 4, 0.3, seed));
    for (int32_t robots : {1, 3, 5}) {
      const auto base = sim::simulate(plan, {.robots = robots});
      sim::SimOptions opts{.robots = robots};
      for (int64_t t = base.schedule.makespan / 5; t < base.schedule.makespan;
           t += base.schedule.makespan / 4 + 1)
        opts.changes.push_back({t, Kind::Restart});
      const auto r = run_checked(plan, opts, "restarts, seed " + std::to_string(seed));
      EXPECT_EQ(r.resumptions, static_cast<int64_t>(opts.changes.size()));
    }
  }
}

TEST(Resumption, PlansTheRestFromAnyIntermediateState) {
  const Plan plan = planner::make_plan(random_structure(6, 6, 5, 0.2, 3));
  for (size_t done : {size_t{0}, plan.actions.size() / 3, plan.actions.size() / 2,
                      plan.actions.size() - 1, plan.actions.size()}) {
    HeightMap h = plan.start();
    for (size_t i = 0; i < done; ++i)
      h.data()[plan.actions[i].cell] += plan.actions[i].op == Op::Add ? 1 : -1;
    const Plan rest = planner::plan_resumption(plan, h);
    const auto check = sim::check_plan(rest);
    EXPECT_TRUE(check.ok()) << "after " << done << " actions: " << check.message();
    EXPECT_EQ(rest.workspace.rows, plan.workspace.rows);
    EXPECT_EQ(rest.target(), plan.target());
    if (done == plan.actions.size()) {
      EXPECT_EQ(rest.operations(), 0);
    }
  }
}

}  // namespace
}  // namespace termes

namespace termes {
namespace {

TEST(Coordinator, EveryTinyInstanceAndEveryArrivalOrder) {
  // Every 2x2 structure with heights up to 2, built by a robot that is there
  // from the start and two more that arrive at every pair of ticks up to 6:
  // no conflict, no deadlock, every block placed exactly once.
  int64_t schedules = 0;
  for (int code = 1; code < 81; ++code) {
    HeightMap input(2, 2);
    for (int i = 0, c = code; i < 4; ++i, c /= 3) input.data()[i] = c % 3;
    const Plan plan = planner::make_plan(input);
    for (int64_t a = 0; a <= 6; a += 2)
      for (int64_t b = a; b <= 6; b += 3) {
        sim::SimOptions opts{.robots = 1};
        opts.changes = {{a, Kind::Join}, {b, Kind::Join}};
        run_checked(plan, opts, "2x2 code " + std::to_string(code));
        ++schedules;
      }
  }
  EXPECT_EQ(schedules, 80 * 7);
}

}  // namespace
}  // namespace termes

namespace termes {
namespace {

TEST(Reservations, AHeightRangeHoldsEveryHeightFromThenOn) {
  // The trip search bounds its walks with these ranges, so they must hold
  // every height a cell will have: min and max of height() over the rest of
  // time, on random promises.
  int64_t changed = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    SplitMix64 rng(seed);
    coordinator::Reservations table = random_promises(seed, rng);
    const Grid& g = table.grid();
    const int64_t horizon = table.quiet_from() + 2;
    for (int32_t c = 0; c < g.cells(); ++c)
      for (int64_t t = 0; t <= horizon; ++t) {
        int32_t lo = table.height(c, t), hi = lo;
        for (int64_t u = t; u <= horizon; ++u) {
          lo = std::min(lo, table.height(c, u));
          hi = std::max(hi, table.height(c, u));
        }
        EXPECT_EQ(table.height_range(c, t), std::make_pair(lo, hi))
            << "seed " << seed << " cell " << c << " time " << t;
        changed += lo != hi;
      }
  }
  EXPECT_GT(changed, 100);  // the promises really change heights
}

TEST(Reservations, AGhostIsAnsweredAsIfReleased) {
  // Random promises on small worlds; then, for each robot and a time, the
  // table with that robot ghosted answers every question exactly as a copy
  // that has really released it; and so with two robots ghosted.
  int64_t compared = 0, differs = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    SplitMix64 rng(seed);
    coordinator::Reservations table = random_promises(seed, rng);
    const Grid& g = table.grid();
    const int64_t horizon = table.quiet_from() + 2;
    std::vector<std::pair<int64_t, int64_t>> a, b;
    for (int32_t robot = 0; robot < 8; ++robot) {
      const auto from = static_cast<int64_t>(rng.next() % static_cast<uint64_t>(horizon));
      coordinator::Reservations released = table;
      released.release(robot, from);
      table.ghost(robot, from);
      for (int32_t c = 0; c < g.cells(); ++c) {
        EXPECT_EQ(table.last_use(c), released.last_use(c)) << "seed " << seed << " cell " << c;
        for (int64_t t = 0; t <= horizon; ++t) {
          EXPECT_EQ(table.occupant(c, t), released.occupant(c, t));
          for (int32_t asking : {robot, (robot + 1) % 8}) {
            table.free_times(c, t, asking, a);
            released.free_times(c, t, asking, b);
            EXPECT_EQ(a, b) << "seed " << seed << " cell " << c << " time " << t;
          }
          ++compared;
        }
      }
      table.unghost();
      for (int32_t c = 0; c < g.cells(); ++c)
        for (int64_t t = from; t <= horizon; ++t)
          differs += table.occupant(c, t) != released.occupant(c, t);
      // Two at once, as for a pair of convoy leaders.
      const int32_t other = (robot + 3) % 8;
      const auto other_from = static_cast<int64_t>(rng.next() % static_cast<uint64_t>(horizon));
      released.release(other, other_from);
      table.ghost(robot, from);
      table.ghost(other, other_from);
      for (int32_t c = 0; c < g.cells(); ++c) {
        EXPECT_EQ(table.last_use(c), released.last_use(c)) << "seed " << seed << " cell " << c;
        for (int64_t t = 0; t <= horizon; ++t) {
          EXPECT_EQ(table.occupant(c, t), released.occupant(c, t));
          table.free_times(c, t, other, a);
          released.free_times(c, t, other, b);
          EXPECT_EQ(a, b) << "seed " << seed << " cell " << c << " time " << t;
        }
      }
      table.unghost();
    }
  }
  EXPECT_GT(compared, 10000);
  EXPECT_GT(differs, 20);  // the released robots really had promises to drop
}

TEST(Coordinator, ConvoysShareTheEiffelTowersOneLaneRamp) {
  // On the Eiffel Tower the spire is fed over one lane of ramp. With
  // convoys (the default), robots out on the grid wait where they acted for
  // a robot behind them, and the team is faster than without; every
  // schedule stays legal.
  const Plan plan =
      planner::make_plan(read_structure(std::string(TERMES_DATA_DIR) + "/eiffel.txt"));
  for (int32_t robots : {2, 3, 8}) {
    sim::SimOptions with{.robots = robots};
    sim::SimOptions without = with;
    without.coordinator.convoy_leaders = 0;
    const auto a = run_checked(plan, with, "convoys, K=" + std::to_string(robots));
    const auto b = run_checked(plan, without, "no convoys, K=" + std::to_string(robots));
    EXPECT_GT(a.stats.convoys, 0) << robots;
    EXPECT_EQ(b.stats.convoys, 0) << robots;
    EXPECT_LT(a.schedule.makespan, b.schedule.makespan) << robots;
  }
}

TEST(Coordinator, ARestartMidConvoyStrandsNobody) {
  // Restarts every 37 ticks through a build full of convoys: each drops
  // every promise, including a leader's wait (on its cell, a neighbour, or
  // a few steps on up the ramp) and its way back, and takes
  // every robot off the grid from where it stands. The build completes,
  // legal, with every block placed once.
  const Plan plan =
      planner::make_plan(read_structure(std::string(TERMES_DATA_DIR) + "/eiffel.txt"));
  sim::SimOptions opts{.robots = 8};
  const auto base = sim::simulate(plan, opts);
  ASSERT_GT(base.stats.convoys, 0);
  ASSERT_GT(base.stats.pair_retreats, 0);  // leaders that walked on, two at a time
  for (int64_t t = 11; t < base.schedule.makespan; t += 37)
    opts.changes.push_back({t, Kind::Restart});
  const auto r = run_checked(plan, opts, "eiffel restarts");
  EXPECT_EQ(r.resumptions, static_cast<int64_t>(opts.changes.size()));
}

TEST(Coordinator, NoRestartStrandsARobotWhoseWayBackCountedOnOthersBlocks) {
  // A trip's way back may step onto blocks that other robots have yet to
  // place. Before every change to the table was checked for it, these
  // schedules left a robot, at some tick, where a restart would have found
  // it with no way down (seed 6, 8 robots: robot 6 on (7, 9) at height 2
  // from tick 65). Now each schedule is restart-safe, and restarting at
  // those ticks completes the build.
  for (uint64_t seed : {6, 7, 10, 11}) {
    const Plan plan = planner::make_plan(random_structure(8, 8, 9, 0.4, seed),
                                         {.tree = planner::TreeKind::Rmst, .trim = true});
    const auto r = run_checked(plan, {.robots = 8}, "seed " + std::to_string(seed));
    sim::SimOptions opts{.robots = 8};
    for (int64_t t = 13; t < r.schedule.makespan; t += 26)
      opts.changes.push_back({t, Kind::Restart});
    run_checked(plan, opts, "seed " + std::to_string(seed) + ", restarts every 26 ticks");
  }
}

TEST(Coordinator, ARestartFreesRobotsParkedBehindOthersOnAWindingRamp) {
  // On a trimmed workspace the ramps wind close to the boundary, so the
  // robot nearest the boundary can be the one behind another in its lane.
  // It used to be declared stranded; now it goes once the one in front has.
  // Tick 800 of Empire State with 4 robots is such a restart.
  const Plan plan = planner::make_plan(
      read_structure(std::string(TERMES_DATA_DIR) + "/empire_state.txt"), {.trim = true});
  sim::SimOptions opts{.robots = 4};
  opts.changes.push_back({800, Kind::Restart});
  run_checked(plan, opts, "empire state, trimmed, restart at 800");
  sim::SimOptions many{.robots = 4};
  for (int64_t t = 50; t < 1700; t += 50) many.changes.push_back({t, Kind::Restart});
  const auto r = run_checked(plan, many, "empire state, trimmed, restarts every 50 ticks");
  EXPECT_EQ(r.resumptions, static_cast<int64_t>(many.changes.size()));
}

}  // namespace
}  // namespace termes

namespace termes {
namespace {

TEST(Reservations, FirstStrandingIsTheFirstTimeSomeoneCannotWalkOff) {
  // Against brute force: at each time in turn, the heights then, every
  // cell's occupant, and a breadth-first search from the boundary.
  auto brute = [](const coordinator::Reservations& table) -> std::optional<int64_t> {
    const Grid& g = table.grid();
    for (int64_t t = 0; t <= table.quiet_from(); ++t) {
      HeightMap h(g.rows, g.cols);
      for (int32_t c = 0; c < g.cells(); ++c) h.data()[c] = table.height(c, t);
      const std::vector<bool> reach = sim::reachable_cells(g, h.data());
      for (int32_t c = 0; c < g.cells(); ++c)
        if (table.occupant(c, t) != coordinator::kNobody && !reach[static_cast<size_t>(c)])
          return t;
    }
    return std::nullopt;
  };
  int64_t stranded = 0, safe = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    SplitMix64 rng(seed);
    const coordinator::Reservations table = random_promises(seed, rng);
    const auto expected = brute(table);
    const auto found = table.first_stranding(0);
    ASSERT_EQ(found.has_value(), expected.has_value()) << "seed " << seed;
    if (!found) {
      ++safe;
      continue;
    }
    ++stranded;
    EXPECT_EQ(found->tick, *expected) << "seed " << seed;
    EXPECT_EQ(table.occupant(found->cell, found->tick), found->robot) << "seed " << seed;
    EXPECT_EQ(table.height(found->cell, found->tick), found->height) << "seed " << seed;
  }
  // Trips planned one after another, unchecked, strand somebody now and then.
  EXPECT_GT(stranded, 0);
  EXPECT_GT(safe, 0);
}

TEST(Reservations, AWayBackOverABlockStillToComeIsAStranding) {
  // The middle of a 3x3 grid is 2 high; its only way down is (0, 1), which
  // a promised block raises to 1 at tick 5. A robot on the middle from time
  // 6 on can walk off; one there at time 3 could not, were the promise
  // dropped then. A parked robot is on its cell at every time.
  const HeightMap start = test::matrix({{0, 0, 0}, {0, 2, 0}, {0, 0, 0}});
  coordinator::Reservations table(Grid{3, 3}, start);
  const Grid& g = table.grid();
  table.reserve_action(g.index(0, 1), 5, +1);
  for (int64_t t = 6; t <= 8; ++t) table.reserve_position(0, g.index(1, 1), t);
  table.reserve_position(0, g.index(0, 1), 9);
  EXPECT_FALSE(table.first_stranding(0).has_value());
  table.reserve_position(0, g.index(1, 1), 3);
  const auto s = table.first_stranding(0);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->tick, 3);
  EXPECT_EQ(s->robot, 0);
  EXPECT_EQ(s->cell, g.index(1, 1));
  EXPECT_EQ(s->height, 2);
  EXPECT_FALSE(table.first_stranding(4).has_value());  // from then on, the block comes first
  coordinator::Reservations parked(Grid{3, 3}, start);
  parked.park(1, g.index(1, 1));
  ASSERT_TRUE(parked.first_stranding(0).has_value());
  EXPECT_EQ(parked.first_stranding(0)->robot, 1);
}

// Row 1 of a 3 x 16 grid between walls too high to climb, closed at the
// right: (1,0) is the only way in. One robot places on (1,11) from (1,10);
// the next stands on that block to place on (1,12). The first is in the
// second's way on its cell and on every neighbour it could step to, so
// only walking on, to (1,13), lets the second come up behind it.
Plan dead_end_plan() {
  Plan p = lane_between_walls("dead end", 16, 3);
  HeightMap& start = *p.initial;
  start(1, 14) = start(1, 15) = 3;
  start(1, 12) = start(1, 13) = 1;
  auto cell = [&](int r, int c) { return p.workspace.index(r, c); };
  for (int c = 1; c <= 14; ++c) p.parent[cell(1, c)] = cell(1, c - 1);
  std::vector<int32_t> route;
  for (int c = 0; c <= 10; ++c) route.push_back(cell(1, c));
  p.add_routed(Op::Add, cell(1, 11), route);
  route.push_back(cell(1, 11));
  p.add_routed(Op::Add, cell(1, 12), route);
  p.input = start;
  p.input(1, 11) = 1;
  p.input(1, 12) = 2;
  return p;
}

// Runs `plan` with the coordinator restarted at each tick before
// `makespan` in turn; run_checked checks every schedule.
void restart_at_every_tick(const Plan& plan, const sim::SimOptions& options, int64_t makespan,
                           const std::string& what) {
  for (int64_t t = 1; t < makespan; ++t) {
    sim::SimOptions opts = options;
    opts.changes = {{t, Kind::Restart}};
    run_checked(plan, opts, what + ", restart at " + std::to_string(t));
  }
}

TEST(Coordinator, ALeaderWalksOnUpADeadEndSoTheRobotBehindCanWork) {
  const Plan plan = dead_end_plan();
  ASSERT_TRUE(sim::check_plan(plan).ok()) << sim::check_plan(plan).message();
  sim::SimOptions with{.robots = 2};
  with.coordinator.overtakes = false;  // the other ways through (below)
  with.coordinator.trains = false;
  sim::SimOptions without = with;
  without.coordinator.convoy_retreat_steps = 1;
  const auto a = run_checked(plan, with, "dead end, retreats");
  const auto b = run_checked(plan, without, "dead end, no retreats");
  EXPECT_EQ(a.stats.retreats, 1);
  EXPECT_EQ(b.stats.retreats, 0);
  // Without a retreat the second robot comes in only once the first is out
  // (47 ticks); behind it, the two share the lane (30).
  EXPECT_GE(b.schedule.makespan, 46);
  EXPECT_LE(a.schedule.makespan, 34);
  // A restart at any tick drops every promise, the leader's wait and its
  // way back past the block that may not be there yet, and still leaves
  // everybody a way out.
  restart_at_every_tick(plan, with, a.schedule.makespan, "dead end");
}

TEST(Coordinator, TwoLeadersRetreatTogetherUpTheEiffelTowersSpiral) {
  // Up the spire's spiral, the next block stands on the one just placed, so
  // a robot right behind two others needs both out of its way. Letting them
  // walk on together shortens the build; every schedule stays legal.
  const Plan plan =
      planner::make_plan(read_structure(std::string(TERMES_DATA_DIR) + "/eiffel.txt"));
  sim::SimOptions with{.robots = 4};
  sim::SimOptions without = with;
  without.coordinator.convoy_pairs = false;
  const auto a = run_checked(plan, with, "eiffel, pairs");
  const auto b = run_checked(plan, without, "eiffel, no pairs");
  EXPECT_GT(a.stats.pair_retreats, 0);
  EXPECT_EQ(b.stats.pair_retreats, 0);
  EXPECT_LT(a.schedule.makespan, b.schedule.makespan);
}

// Runs a dead-end lane plan with one way for two robots to share it on
// (`with`) and off (`without`): one robot at a time takes 47 ticks, the
// two together at most 30 with that way used once (`count`), and a
// restart at any tick of it strands nobody.
void expect_dead_end_shared(const Plan& plan, const sim::SimOptions& with,
                            const sim::SimOptions& without,
                            int64_t coordinator::CoordinatorStats::*count,
                            const std::string& what) {
  const auto a = run_checked(plan, with, what);
  const auto b = run_checked(plan, without, what + ", not");
  EXPECT_EQ(a.stats.*count, 1) << what;
  EXPECT_EQ(b.stats.*count, 0) << what;
  EXPECT_GE(b.schedule.makespan, 46) << what;
  EXPECT_LE(a.schedule.makespan, 30) << what;
  restart_at_every_tick(plan, with, a.schedule.makespan, what);
}

TEST(Coordinator, ATripOvertakesARobotStillInTheReservoirUpADeadEnd) {
  // The second robot goes first, waits on (1,12) further up the lane, and
  // steps back onto the first one's block once it is placed: the first,
  // planned again behind it, places at the same tick and leaves first.
  const Plan plan = dead_end_plan();
  sim::SimOptions with{.robots = 2};
  with.coordinator.convoy_leaders = 0;  // no convoys or trains: overtakes alone
  with.coordinator.trains = false;
  sim::SimOptions without = with;
  without.coordinator.overtakes = false;
  // The second robot waits beyond the first one's block: a restart, which
  // drops that block if it is not placed yet, still leaves everybody a way
  // out.
  expect_dead_end_shared(plan, with, without, &coordinator::CoordinatorStats::overtakes,
                         "dead end, overtaken");
}

// The dead end's two blocks taken down again: the top one from (1,11),
// then (1,11) itself from (1,10).
Plan dead_end_removal_plan() {
  const Plan built = dead_end_plan();
  Plan p = built;
  p.actions.clear();
  p.initial = built.input;
  p.input = *built.initial;
  auto cell = [&](int r, int c) { return p.workspace.index(r, c); };
  std::vector<int32_t> route;
  for (int c = 0; c <= 11; ++c) route.push_back(cell(1, c));
  p.add_routed(Op::Remove, cell(1, 12), route);
  route.pop_back();
  p.add_routed(Op::Remove, cell(1, 11), route);
  return p;
}

TEST(Coordinator, BothRobotsTakeTheDeadEndAsATrain) {
  // Both robots are free at the start and the second block stands on the
  // first: they go up together, the second robot first, and it waits on
  // (1,12) until the first block is placed below it.
  sim::SimOptions with{.robots = 2};
  with.coordinator.convoy_leaders = 0;  // trains alone
  with.coordinator.overtakes = false;
  sim::SimOptions without = with;
  without.coordinator.trains = false;
  expect_dead_end_shared(dead_end_plan(), with, without, &coordinator::CoordinatorStats::trains,
                         "dead end, train");
  // Taking the lane down again, the robot for the top block goes first, and
  // once it has it steps on onto that cell, freeing (1,11) for the other.
  const Plan down = dead_end_removal_plan();
  ASSERT_TRUE(sim::check_plan(down).ok()) << sim::check_plan(down).message();
  expect_dead_end_shared(down, with, without, &coordinator::CoordinatorStats::trains,
                         "dead end down, train");
}

// The dead end with a third block, on (1,13), standing on the second:
// three robots must be up the lane in the reverse of the order they act in.
Plan dead_end_three_plan() {
  Plan p = dead_end_plan();
  (*p.initial)(1, 13) = 2;
  p.input(1, 13) = 3;
  std::vector<int32_t> route;
  for (int c = 0; c <= 12; ++c) route.push_back(p.workspace.index(1, c));
  p.add_routed(Op::Add, p.workspace.index(1, 13), route);
  return p;
}

TEST(Coordinator, ThreeRobotsTakeTheDeadEndAsOneTrain) {
  // The trips are planned in the order the blocks come: the first robot's
  // waits in the reservoir and comes just in time, and the two deeper ones
  // get up the lane ahead of it. Planned deepest first, the deepest came
  // just in time and the others could not get in behind it.
  const Plan plan = dead_end_three_plan();
  ASSERT_TRUE(sim::check_plan(plan).ok()) << sim::check_plan(plan).message();
  sim::SimOptions with{.robots = 3};
  with.coordinator.convoy_leaders = 0;  // trains alone
  with.coordinator.overtakes = false;
  sim::SimOptions without = with;
  without.coordinator.trains = false;
  const auto a = run_checked(plan, with, "dead end, three, train");
  const auto b = run_checked(plan, without, "dead end, three, no train");
  EXPECT_EQ(a.stats.trains, 1);
  EXPECT_EQ(a.stats.train_trips, 3);
  // One trip at a time, each robot comes in once the one before is out.
  EXPECT_LT(a.schedule.makespan + 20, b.schedule.makespan)
      << a.schedule.makespan << " vs " << b.schedule.makespan;
  restart_at_every_tick(plan, with, a.schedule.makespan, "dead end, three");
}

TEST(Coordinator, TripsOvertakeInPairsUpTheEiffelTowersSpiral) {
  // Up the spire, a trip may get ahead of the robots for the two blocks
  // before its own together; every schedule stays legal, and the build is
  // shorter than one robot at a time, and than with no overtakes.
  const Plan plan =
      planner::make_plan(read_structure(std::string(TERMES_DATA_DIR) + "/eiffel.txt"));
  sim::SimOptions pairs{.robots = 8};
  pairs.coordinator.overtake_group = 2;
  sim::SimOptions singles = pairs;
  singles.coordinator.overtake_group = 1;
  sim::SimOptions none = pairs;
  none.coordinator.overtakes = false;
  const auto a = run_checked(plan, pairs, "eiffel, overtaking pairs");
  const auto b = run_checked(plan, singles, "eiffel, overtaking singles");
  const auto c = run_checked(plan, none, "eiffel, no overtakes");
  EXPECT_GT(a.stats.overtakes, b.stats.overtakes);
  EXPECT_GT(b.stats.overtakes, 0);
  EXPECT_EQ(c.stats.overtakes, 0);
  EXPECT_LT(a.schedule.makespan, b.schedule.makespan);
  EXPECT_LT(b.schedule.makespan, c.schedule.makespan);
}

TEST(Coordinator, TrainsTakeChainsUpTheEiffelTowersSpiralAndStayLegal) {
  // Robots free now or soon take a chain of the spire's blocks together,
  // some of them on a trip that waits for their current one to end. Every
  // schedule is legal and builds the target: with robots leaving while
  // they still owe a train's trip, and with the coordinator restarted,
  // which drops every promise, during the spire.
  const Plan plan =
      planner::make_plan(read_structure(std::string(TERMES_DATA_DIR) + "/eiffel.txt"));
  sim::SimOptions with{.robots = 8, .order = sim::TaskOrder::Urgency};
  with.coordinator.trains = true;
  sim::SimOptions without = with;
  without.coordinator.trains = false;
  const auto a = run_checked(plan, with, "eiffel, trains");
  const auto b = run_checked(plan, without, "eiffel, no trains");
  EXPECT_GT(a.stats.trains, 0);
  EXPECT_GE(a.stats.train_trips, 2 * a.stats.trains);
  EXPECT_EQ(b.stats.trains, 0);
  for (int64_t t = 500; t < a.schedule.makespan; t += 400) {
    sim::SimOptions leave = with;
    leave.changes = {{t, Kind::Leave, 2}, {t + 5, Kind::Leave, 5}};
    const auto r = run_checked(plan, leave, "eiffel, trains, leave at " + std::to_string(t));
    EXPECT_EQ(r.schedule.robots, 8);
    sim::SimOptions restart = with;
    restart.changes = {{t, Kind::Restart}};
    run_checked(plan, restart, "eiffel, trains, restart at " + std::to_string(t));
  }
}

}  // namespace
}  // namespace termes
