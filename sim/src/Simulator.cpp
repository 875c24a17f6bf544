#include "termes/sim/Simulator.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <stdexcept>

namespace termes::sim {

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}
}  // namespace

SimResult simulate(const Plan& plan, const SimOptions& options) {
  const planner::TaskGraph graph = planner::build_task_graph(plan, options.tasks);
  coordinator::Coordinator coord(plan, graph, options.coordinator);
  for (int32_t k = 0; k < options.robots; ++k) coord.add_robot();

  SimResult res;
  res.tasks = static_cast<int64_t>(graph.tasks.size());
  res.edges = graph.edges;
  res.plan_ticks = graph.total_plan_ticks;
  res.critical_path_ticks = graph.critical_path_ticks;
  // Valid for the largest team there ever is: the initial one plus every join.
  const auto joins = std::count_if(options.changes.begin(), options.changes.end(),
                                   [](const TeamChange& c) { return c.robot < 0; });
  res.lower_bound = graph.makespan_lower_bound(options.robots + static_cast<int32_t>(joins));
  Schedule& s = res.schedule;
  s.workspace = plan.workspace;
  s.initial = plan.initial;
  s.target = plan.target();

  std::vector<TeamChange> changes = options.changes;
  std::stable_sort(changes.begin(), changes.end(),
                   [](const TeamChange& a, const TeamChange& b) { return a.tick < b.tick; });
  size_t next_change = 0;
  // A correct coordinator finishes long before this; past it, something loops.
  const int64_t give_up = 4 * graph.total_plan_ticks + 1000;
  std::vector<double> tick_seconds, planning_seconds;
  while (!coord.finished()) {
    for (; next_change < changes.size() && changes[next_change].tick <= coord.now();
         ++next_change) {
      if (changes[next_change].robot < 0)
        coord.add_robot();
      else
        coord.remove_robot(changes[next_change].robot);
    }
    if (coord.robots_active() == 0 && coord.trips_left() > 0)
      throw std::invalid_argument("every robot left before the build was done");
    if (coord.now() > give_up) throw std::logic_error("simulation did not finish");
    const int64_t trips_before = coord.stats().trips;
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<ScheduleEvent> events = coord.step();
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    tick_seconds.push_back(dt);
    if (coord.stats().trips > trips_before) planning_seconds.push_back(dt);
    s.events.insert(s.events.end(), events.begin(), events.end());
  }
  s.robots = coord.robots_ever();
  s.makespan = s.events.empty() ? 0 : s.events.back().tick + 1;
  res.operations = std::count_if(s.events.begin(), s.events.end(), [](const ScheduleEvent& e) {
    return e.action == RobotAction::Place || e.action == RobotAction::Remove;
  });
  res.stats = coord.stats();
  if (!tick_seconds.empty()) {
    res.max_tick_seconds = *std::max_element(tick_seconds.begin(), tick_seconds.end());
    res.mean_tick_seconds = std::accumulate(tick_seconds.begin(), tick_seconds.end(), 0.0) /
                            static_cast<double>(tick_seconds.size());
    res.median_tick_seconds = median(tick_seconds);
    res.median_planning_tick_seconds = median(planning_seconds);
  }
  return res;
}

}  // namespace termes::sim
