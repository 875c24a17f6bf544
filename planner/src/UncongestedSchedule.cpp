#include "termes/planner/UncongestedSchedule.hpp"

#include <algorithm>
#include <functional>
#include <queue>
#include <utility>
#include <vector>

namespace termes::planner {

int64_t uncongested_makespan(const TaskGraph& graph, int32_t robots) {
  const size_t n = graph.tasks.size();
  if (n == 0) return 0;
  std::vector<int32_t> waiting(graph.predecessor_count.begin(), graph.predecessor_count.end());
  std::vector<int64_t> act_after(n, 0);  // one past the latest predecessor action
  std::vector<int32_t> ready;
  for (size_t t = 0; t < n; ++t)
    if (waiting[t] == 0) ready.push_back(static_cast<int32_t>(t));
  // Robots by the time they are free, earliest first.
  std::priority_queue<int64_t, std::vector<int64_t>, std::greater<>> free_at;
  for (int32_t k = 0; k < std::max(robots, 1); ++k) free_at.push(0);
  int64_t makespan = 0;
  for (size_t taken = 0; taken < n; ++taken) {
    // A DAG always has a ready task while some are left: tasks become ready
    // when their last predecessor is taken, not when it is done.
    const int64_t now = free_at.top();
    free_at.pop();
    size_t best = 0;
    int64_t best_act = 0;
    for (size_t i = 0; i < ready.size(); ++i) {
      const int32_t t = ready[i];
      const Trip& first = graph.trips[graph.tasks[t].first_trip];
      const int64_t act = std::max(now + first.min_in, act_after[t]);
      if (i == 0 || act < best_act ||
          (act == best_act && graph.tasks[t].priority > graph.tasks[ready[best]].priority)) {
        best = i;
        best_act = act;
      }
    }
    const int32_t task = ready[best];
    ready[best] = ready.back();
    ready.pop_back();
    const Task& t = graph.tasks[task];
    int64_t time = now, last_act = 0;
    for (int64_t j = t.first_trip; j < t.first_trip + t.trip_count; ++j) {
      const Trip& trip = graph.trips[j];
      last_act = std::max(time + trip.min_in, j == t.first_trip ? act_after[task] : 0);
      time = last_act + 1 + trip.min_out;
    }
    makespan = std::max(makespan, time);
    free_at.push(time);
    for (int32_t s : graph.successors_of(task)) {
      act_after[s] = std::max(act_after[s], last_act + 1);
      if (--waiting[s] == 0) ready.push_back(s);
    }
  }
  return makespan;
}

}  // namespace termes::planner
