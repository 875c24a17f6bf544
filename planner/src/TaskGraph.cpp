#include "termes/planner/TaskGraph.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "termes/planner/BlockReuse.hpp"

namespace termes::planner {

namespace {

// Moves from the nearest boundary cell to `cell`.
int32_t boundary_distance(const Grid& g, int32_t cell) {
  const int32_t r = g.row(cell), c = g.col(cell);
  return std::min({r, c, g.rows - 1 - r, g.cols - 1 - c});
}

// Shortest conceivable walks, in ticks from entering, to standing on a cell
// at a height. The coordinator does each cell's actions in plan order
// (write-after-write edges here, and a new action goes after every promised
// use of its cell), so whatever the schedule, a cell's height at any time is
// one it has at some step of the plan: within [lo, hi] of its plan history.
// A robot enters at height <= 1, and every move goes to a neighbour whose
// height differs by at most one. Breadth-first search over (cell, height)
// with heights in those ranges gives walks no schedule can beat; they also
// respect the geometric bound max(boundary distance, climb), which they refine
// where the tall cells lie far from the boundary or off the straight way.
class WalkBound {
 public:
  WalkBound(const Grid& g, const Plan& plan) {
    HeightMap h = plan.start();
    lo_.assign(h.data(), h.data() + h.size());
    hi_ = lo_;
    for (const Action& a : plan.actions) {
      int32_t& v = h.data()[a.cell];
      v += a.op == Op::Add ? 1 : -1;
      lo_[a.cell] = std::min(lo_[a.cell], v);
      hi_[a.cell] = std::max(hi_[a.cell], v);
    }
    offset_.assign(static_cast<size_t>(g.cells()) + 1, 0);
    for (int32_t c = 0; c < g.cells(); ++c) offset_[c + 1] = offset_[c] + hi_[c] - lo_[c] + 1;
    dist_.assign(static_cast<size_t>(offset_.back()), -1);
    std::vector<int64_t> queue;
    for (int32_t c = 0; c < g.cells(); ++c)
      if (g.is_boundary(c))
        for (int32_t v = lo_[c]; v <= std::min(hi_[c], 1); ++v) {
          dist_[index(c, v)] = 1;
          queue.push_back(index(c, v));
        }
    int32_t nb[4];
    for (size_t q = 0; q < queue.size(); ++q) {
      const int64_t st = queue[q];
      const auto c = static_cast<int32_t>(std::upper_bound(offset_.begin(), offset_.end(), st) -
                                          offset_.begin() - 1);
      const int32_t v = lo_[c] + static_cast<int32_t>(st - offset_[c]);
      for (int i = 0, k = g.neighbours(c, nb); i < k; ++i) {
        const int32_t y = nb[i];
        for (int32_t w = std::max(lo_[y], v - 1); w <= std::min(hi_[y], v + 1); ++w)
          if (dist_[index(y, w)] < 0) {
            dist_[index(y, w)] = dist_[st] + 1;
            queue.push_back(index(y, w));
          }
      }
    }
  }
  /// Ticks from the reservoir to standing on `cell` at `height` (enter and
  /// moves), or -1 if no walk is conceivable.
  int32_t walk(int32_t cell, int32_t height) const {
    if (height < lo_[cell] || height > hi_[cell]) return -1;
    return dist_[index(cell, height)];
  }

 private:
  int64_t index(int32_t cell, int32_t height) const { return offset_[cell] + height - lo_[cell]; }
  std::vector<int32_t> lo_, hi_;
  std::vector<int64_t> offset_;
  std::vector<int32_t> dist_;
};

// Fills the shortest conceivable trip for an action on `cell` at `height`:
// from outside if the world rules allow it there, else from the neighbour
// with the shortest conceivable walk in (WalkBound), and back the same way.
void fill_min_ticks(const Grid& g, const WalkBound& walks, Trip& t) {
  const bool from_outside = g.is_boundary(t.cell) && ((t.op == Op::Add && t.height == 0) ||
                                                      (t.op == Op::Remove && t.height == 1));
  if (from_outside) {
    t.min_in = t.min_out = 0;
    t.min_ticks = 1;
    return;
  }
  // The robot must stand level with the target (add) or one below (remove);
  // it steps onto the grid at height <= 1 and climbs one block per move.
  const int32_t stand_height = t.op == Op::Add ? t.height : t.height - 1;
  int32_t nb[4];
  const int k = g.neighbours(t.cell, nb);
  int32_t best = std::numeric_limits<int32_t>::max();
  for (int i = 0; i < k; ++i) {
    const int32_t geometric = 1 + std::max(boundary_distance(g, nb[i]), stand_height - 1);
    const int32_t w = walks.walk(nb[i], stand_height);
    if (w >= 0) best = std::min(best, std::max(w, geometric));
  }
  if (best == std::numeric_limits<int32_t>::max())  // not in a legal plan; stay a bound
    for (int i = 0; i < k; ++i)
      best = std::min(best, 1 + std::max(boundary_distance(g, nb[i]), stand_height - 1));
  t.min_in = best;   // enter, then walk
  t.min_out = best;  // walk back, then exit
  t.min_ticks = t.min_in + 1 + t.min_out;
}

}  // namespace

int64_t TaskGraph::makespan_lower_bound(int32_t robots) const {
  const int64_t k = std::max<int32_t>(robots, 1);
  return std::max(cell_chain_ticks, (total_min_ticks + k - 1) / k);
}

TaskGraph build_task_graph(const Plan& plan, const TaskGraphOptions& options) {
  const Grid& g = plan.workspace;
  const int32_t max_trips = std::max<int32_t>(options.max_trips_per_task, 1);
  TaskGraph graph;
  graph.trips.reserve(plan.actions.size());

  const WalkBound walks(g, plan);
  HeightMap heights = plan.start();
  int32_t* h = heights.data();
  std::vector<int32_t> last_writer(g.cells(), -1);       // task that last wrote each cell
  std::vector<std::vector<int32_t>> readers(g.cells());  // tasks reading it since
  std::vector<int64_t> last_op_tick(g.cells(), -1);      // for cell_chain_ticks
  std::vector<int32_t> stamp;                            // dedupes a task's predecessors
  std::vector<std::vector<int32_t>> preds;
  std::vector<int32_t> task_route;  // route of the task's first trip
  std::vector<int32_t> route;

  auto add_pred = [&](int32_t task, int32_t pred) {
    if (pred < 0 || pred == task || stamp[pred] == task) return;
    stamp[pred] = task;
    preds[task].push_back(pred);
  };

  for (size_t i = 0; i < plan.actions.size(); ++i) {
    const Action& a = plan.actions[i];
    if (a.carry)
      throw std::invalid_argument(
          "plans with carried blocks (--reuse) are single-robot; plan without --reuse");
    route = action_route(plan, a);
    Trip trip;
    trip.action = static_cast<int64_t>(i);
    trip.op = a.op;
    trip.cell = a.cell;
    trip.stand = route.empty() ? kReservoir : route.back();
    trip.height = h[a.cell];
    trip.plan_ticks = route.empty() ? 1 : static_cast<int32_t>(2 * route.size() + 1);
    fill_min_ticks(g, walks, trip);

    // A trip joins the open task if it has the same operation and stands in
    // the subtree below the task's first standing cell.
    bool joins = false;
    if (!graph.tasks.empty()) {
      const Task& open = graph.tasks.back();
      const size_t depth = task_route.size();
      joins = open.op == a.op && open.trip_count < max_trips && route.size() >= depth &&
              std::equal(task_route.begin(), task_route.end(), route.begin());
    }
    if (!joins) {
      Task t;
      t.first_trip = static_cast<int64_t>(graph.trips.size());
      t.op = a.op;
      graph.tasks.push_back(t);
      preds.emplace_back();
      stamp.push_back(-1);
      task_route = route;
    }
    const auto task = static_cast<int32_t>(graph.tasks.size() - 1);
    Task& t = graph.tasks.back();
    ++t.trip_count;
    t.work_ticks += trip.plan_ticks;

    for (int32_t r : route) {
      add_pred(task, last_writer[r]);
      if (readers[r].empty() || readers[r].back() != task) readers[r].push_back(task);
    }
    add_pred(task, last_writer[a.cell]);
    for (int32_t r : readers[a.cell]) add_pred(task, r);
    readers[a.cell].clear();
    last_writer[a.cell] = task;

    const int64_t op_tick = std::max<int64_t>(trip.min_in, last_op_tick[a.cell] + 1);
    last_op_tick[a.cell] = op_tick;
    graph.cell_chain_ticks = std::max(graph.cell_chain_ticks, op_tick + 1 + trip.min_out);
    graph.total_plan_ticks += trip.plan_ticks;
    graph.total_min_ticks += trip.min_ticks;
    h[a.cell] += a.op == Op::Add ? 1 : -1;
    graph.trips.push_back(trip);
  }

  // Successor lists in CSR form, and priorities backwards in plan order.
  const size_t n = graph.tasks.size();
  graph.predecessor_count.assign(n, 0);
  graph.successor_begin.assign(n + 1, 0);
  for (size_t t = 0; t < n; ++t) {
    graph.predecessor_count[t] = static_cast<int32_t>(preds[t].size());
    for (int32_t p : preds[t]) ++graph.successor_begin[p + 1];
  }
  for (size_t t = 0; t < n; ++t) graph.successor_begin[t + 1] += graph.successor_begin[t];
  graph.successors.resize(graph.successor_begin[n]);
  graph.edges = graph.successor_begin[n];
  std::vector<int64_t> fill(graph.successor_begin.begin(), graph.successor_begin.end() - 1);
  for (size_t t = 0; t < n; ++t)
    for (int32_t p : preds[t]) graph.successors[fill[p]++] = static_cast<int32_t>(t);
  for (size_t t = n; t-- > 0;) {
    int64_t tail = 0;
    for (int32_t s : graph.successors_of(static_cast<int32_t>(t)))
      tail = std::max(tail, graph.tasks[s].priority);
    graph.tasks[t].priority = graph.tasks[t].work_ticks + tail;
    graph.critical_path_ticks = std::max(graph.critical_path_ticks, graph.tasks[t].priority);
  }
  return graph;
}

}  // namespace termes::planner
