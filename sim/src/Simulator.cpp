#include "termes/sim/Simulator.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "termes/planner/UncongestedSchedule.hpp"

namespace termes::sim {

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

SimResult simulate_once(const Plan& plan, const SimOptions& options) {
  coordinator::Build build(plan, {.tasks = options.tasks, .coordinator = options.coordinator});
  int32_t next_id = 0;
  std::vector<int32_t> where;  // per robot: its cell, kNobody in the reservoir, -2 = gone
  constexpr int32_t kGone = -2;
  auto join = [&] {
    build.add_robot(next_id++);
    where.push_back(coordinator::kNobody);
  };
  for (int32_t k = 0; k < options.robots; ++k) join();

  SimResult res;
  const planner::TaskGraph& graph = build.graph();
  res.tasks = static_cast<int64_t>(graph.tasks.size());
  res.edges = graph.edges;
  res.plan_ticks = graph.total_plan_ticks;
  res.critical_path_ticks = graph.critical_path_ticks;
  // Valid for the largest team there ever is: the initial one plus every join.
  const auto joins =
      std::count_if(options.changes.begin(), options.changes.end(),
                    [](const TeamChange& c) { return c.kind == TeamChange::Kind::Join; });
  const int32_t largest_team = options.robots + static_cast<int32_t>(joins);
  res.lower_bound = graph.makespan_lower_bound(largest_team);
  res.uncongested = planner::uncongested_makespan(graph, largest_team);
  Schedule& s = res.schedule;
  s.workspace = plan.workspace;
  s.initial = plan.initial;
  s.target = plan.target();

  std::vector<TeamChange> changes = options.changes;
  std::stable_sort(changes.begin(), changes.end(),
                   [](const TeamChange& a, const TeamChange& b) { return a.tick < b.tick; });
  size_t next_change = 0;
  // A correct coordinator finishes long before this; past it, something loops.
  int64_t give_up = 4 * graph.total_plan_ticks + 1000;
  std::vector<double> tick_seconds, planning_seconds;
  while (!build.finished()) {
    for (; next_change < changes.size() && changes[next_change].tick <= build.now();
         ++next_change) {
      const TeamChange& c = changes[next_change];
      switch (c.kind) {
        case TeamChange::Kind::Join: join(); break;
        case TeamChange::Kind::Leave:
          if (c.robot < 0 || c.robot >= next_id)
            throw std::invalid_argument("a robot that does not exist cannot leave");
          build.remove_robot(c.robot);
          break;
        case TeamChange::Kind::Restart: {
          std::vector<std::pair<int32_t, int32_t>> team;
          for (int32_t k = 0; k < next_id; ++k)
            if (where[k] != kGone) team.emplace_back(k, where[k]);
          build.resume(build.heights(), team);
          give_up = build.now() + 4 * build.graph().total_plan_ticks + 1000;
          break;
        }
      }
    }
    if (build.robots_active() == 0 && build.trips_left() > 0)
      throw std::invalid_argument("every robot left before the build was done");
    if (build.now() > give_up) throw std::logic_error("simulation did not finish");
    const int64_t trips_before = build.stats().trips;
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<ScheduleEvent> events = build.step();
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    tick_seconds.push_back(dt);
    if (build.stats().trips > trips_before) planning_seconds.push_back(dt);
    for (const ScheduleEvent& e : events) {
      if (e.action == RobotAction::Enter || e.action == RobotAction::Move) where[e.robot] = e.cell;
      if (e.action == RobotAction::Exit) where[e.robot] = coordinator::kNobody;
    }
    s.events.insert(s.events.end(), events.begin(), events.end());
    // Robots that have left are gone for good once back in the reservoir.
    for (int32_t k = 0; k < next_id; ++k)
      if (where[k] == coordinator::kNobody && !build.has_robot(k)) where[k] = kGone;
  }
  s.robots = next_id;
  s.makespan = s.events.empty() ? 0 : s.events.back().tick + 1;
  res.operations = std::count_if(s.events.begin(), s.events.end(),
                                 [](const ScheduleEvent& e) { return is_block_action(e.action); });
  res.stats = build.stats();
  res.resumptions = build.resumptions();
  if (!tick_seconds.empty()) {
    res.max_tick_seconds = *std::max_element(tick_seconds.begin(), tick_seconds.end());
    res.mean_tick_seconds = std::accumulate(tick_seconds.begin(), tick_seconds.end(), 0.0) /
                            static_cast<double>(tick_seconds.size());
    res.median_tick_seconds = median(tick_seconds);
    res.median_planning_tick_seconds = median(planning_seconds);
  }
  res.order = options.coordinator.layered ? TaskOrder::Layers : TaskOrder::Urgency;
  res.candidates = options.coordinator.candidates;
  return res;
}
}  // namespace

SimResult simulate(const Plan& plan, const SimOptions& options) {
  SimOptions urgency = options, layers = options;
  urgency.coordinator.layered = false;
  layers.coordinator.layered = true;
  switch (options.order) {
    case TaskOrder::Urgency: return simulate_once(plan, urgency);
    case TaskOrder::Layers: return simulate_once(plan, layers);
    case TaskOrder::Faster: break;
  }
  // The portfolio, in order of preference on ties: both orders with the
  // given candidate count, then with a single candidate.
  std::vector<SimOptions> portfolio = {urgency, layers};
  if (options.coordinator.candidates != 1) {
    for (SimOptions o : {urgency, layers}) {
      o.coordinator.candidates = 1;
      portfolio.push_back(o);
    }
  }
  SimResult best = simulate_once(plan, portfolio.front());
  for (size_t i = 1; i < portfolio.size(); ++i) {
    SimResult r = simulate_once(plan, portfolio[i]);
    if (r.schedule.makespan < best.schedule.makespan) best = std::move(r);
  }
  return best;
}

}  // namespace termes::sim
