#include "termes/coordinator/TripPlanner.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <queue>

namespace termes::coordinator {

namespace {

constexpr int32_t kOff = -1;  // the robot is in the reservoir
enum class Step : int8_t { Start, Wait, Enter, Move, Act, Exit };

int32_t boundary_distance(const Grid& g, int32_t cell) {
  const int32_t r = g.row(cell), c = g.col(cell);
  return std::min({r, c, g.rows - 1 - r, g.cols - 1 - c});
}

// The best cost found per search state: open addressing with linear
// probing, reused from search to search (a stamp marks the live slots), since
// a trip search touches thousands of states and a node-based hash map spent
// most of the time allocating.
class SeenTable {
 public:
  struct Slot {
    uint64_t key;
    int64_t time;
    int32_t on_grid;
    uint32_t stamp;
    bool closed;
  };
  void clear() {
    size_ = 0;
    if (++stamp_ == 0) {  // the stamp wrapped: really empty the slots once
      for (Slot& sl : slots_) sl.stamp = 0;
      stamp_ = 1;
    }
    if (slots_.empty()) grow(1 << 12);
  }
  /// The slot for `key`, and whether it was just created.
  std::pair<Slot*, bool> find_or_insert(uint64_t key) {
    if (2 * (size_ + 1) > slots_.size()) grow(slots_.size() * 2);
    Slot* sl = probe(key);
    if (sl->stamp == stamp_) return {sl, false};
    *sl = Slot{key, 0, 0, stamp_, false};
    ++size_;
    return {sl, true};
  }
  Slot& at(uint64_t key) { return *probe(key); }

 private:
  Slot* probe(uint64_t key) {
    const size_t mask = slots_.size() - 1;
    for (size_t i = (key * 0x9E3779B97F4A7C15ull) >> 20;; ++i) {
      Slot& sl = slots_[i & mask];
      if (sl.stamp != stamp_ || sl.key == key) return &sl;
    }
  }
  void grow(size_t capacity) {
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.assign(capacity, Slot{0, 0, 0, 0, false});
    const uint32_t live = stamp_;
    stamp_ = 1;
    size_ = 0;
    for (const Slot& sl : old)
      if (sl.stamp == live) {
        Slot moved = sl;
        moved.stamp = stamp_;
        *probe(sl.key) = moved;
        ++size_;
      }
  }
  std::vector<Slot> slots_;
  uint32_t stamp_ = 1;
  size_t size_ = 0;
};

SeenTable& seen_table() {
  static thread_local SeenTable table;
  return table;
}

struct Node {
  int64_t time;
  int32_t cell;
  int32_t parent;
  int8_t acted;
  Step step;
  int32_t on_grid = 0;  ///< ticks spent on the grid so far: the tie-breaking cost
};

class Search {
 public:
  Search(const Reservations& table, const TripRequest& req)
      : t_(table),
        g_(table.grid()),
        req_(req),
        delta_(req.evacuate()      ? 0
               : req.op == Op::Add ? 1
                                   : -1) {
    int32_t nb[4];
    const int k = g_.neighbours(req.cell, nb);
    best_nb_ = g_.rows + g_.cols;
    for (int i = 0; i < k; ++i) best_nb_ = std::min(best_nb_, boundary_distance(g_, nb[i]));
    action_from_ = table.last_use(req.cell) + 1;
    // Nobody else touches the target from action_from_ on, so the height the
    // robot must stand at is known now: level with it to add, one below to
    // remove.
    const int32_t target = table.height(req.cell, action_from_);
    stand_height_ = req.evacuate() ? 0 : req.op == Op::Add ? target : target - 1;
    outside_ok_ = g_.is_boundary(req.cell) && stand_height_ == 0;
    // Climbing to the standing height takes a move per block past the first.
    const int32_t climb = std::max(best_nb_, stand_height_ - 1);
    min_in_ = outside_ok_ ? 0 : 1 + climb;
    out_after_ = climb + 1;
    // Boundary cells, most promising first, for entering lazily.
    for (int32_t c = 0; c < g_.cells(); ++c)
      if (g_.is_boundary(c)) entries_.push_back(c);
    std::stable_sort(entries_.begin(), entries_.end(),
                     [&](int32_t a, int32_t b) { return entry_heuristic(a) < entry_heuristic(b); });
  }

  int64_t min_in() const { return min_in_; }
  // Ticks from the reservoir to a standing cell by the shortest legal walk
  // on the heights as they will be when the action may first happen; the
  // lower bound min_in() if no standing cell is reachable on them.
  int64_t walk_in() const {
    if (outside_ok_) return 0;
    const int32_t n = g_.cells();
    std::vector<int32_t> dist(n, -1), queue;
    queue.reserve(n);
    auto h = [&](int32_t c) { return t_.height(c, action_from_); };
    for (int32_t c = 0; c < n; ++c)
      if (g_.is_boundary(c) && h(c) <= 1) {
        dist[c] = 1;
        queue.push_back(c);
      }
    int32_t nb[4];
    for (size_t i = 0; i < queue.size(); ++i) {
      const int32_t v = queue[i];
      if (g_.adjacent(v, req_.cell) && h(v) == stand_height_) return dist[v];
      const int k = g_.neighbours(v, nb);
      for (int j = 0; j < k; ++j)
        if (dist[nb[j]] < 0 && nb[j] != req_.cell && std::abs(h(nb[j]) - h(v)) <= 1) {
          dist[nb[j]] = dist[v] + 1;
          queue.push_back(nb[j]);
        }
    }
    return min_in_;
  }
  int64_t action_from() const { return action_from_; }

  std::optional<PlannedTrip> run(int64_t start, int64_t max_expansions,
                                 int64_t end_before = std::numeric_limits<int64_t>::max()) {
    nodes_.clear();
    seen_.clear();
    cursors_.clear();
    open_ = {};
    t0_ = start;
    quiet_ = std::max({t_.quiet_from(), action_from_, start});
    push(Node{start, req_.evacuate() ? req_.start_cell : kOff, -1,
              static_cast<int8_t>(req_.evacuate() ? 1 : 0), Step::Start});
    int64_t expansions = 0;
    while (!open_.empty()) {
      const auto [f, on_grid, neg_time, id] = open_.top();
      open_.pop();
      // Every trip left ends at f or later: none beats the bound.
      if (f + t0_ >= end_before) return std::nullopt;
      if (id < 0) {  // the next boundary cell an off-grid robot could enter
        if (++expansions > max_expansions) return std::nullopt;
        enter_next(-id - 1);
        continue;
      }
      const Node n = nodes_[id];
      SeenTable::Slot& b = seen_.at(key(n));
      if (b.closed || b.time != n.time || b.on_grid != n.on_grid) continue;  // stale
      b.closed = true;
      if (n.cell == kOff && n.acted) return build(id, expansions);
      if (++expansions > max_expansions) return std::nullopt;
      expand(id, n);
    }
    return std::nullopt;
  }

 private:
  int32_t height(int32_t cell, int64_t time, bool acted) const {
    return t_.height(cell, time) + (acted && cell == req_.cell ? delta_ : 0);
  }
  // Nobody else may be on `cell` at `time`, and no block action forbids it.
  bool free_at(int32_t cell, int64_t time) const {
    const int32_t o = t_.occupant(cell, time);
    return (o == kNobody || o == req_.robot) && !t_.acted_around(cell, time);
  }
  bool can_act(int32_t stand_height, int64_t tick) const {
    if (tick < action_from_) return false;
    const int32_t target = t_.height(req_.cell, tick);
    const bool legal =
        req_.op == Op::Add ? stand_height == target : target >= 1 && stand_height == target - 1;
    return legal && t_.occupant(req_.cell, tick) == kNobody &&
           t_.occupant(req_.cell, tick + 1) == kNobody;
  }
  // Ticks still needed at least, from `cell` at height `h`: every move
  // changes the height by at most one, and the exit is at height <= 1.
  // Consistent, since a move changes each term by at most one.
  int64_t heuristic(int32_t cell, int32_t h, bool acted) const {
    if (cell == kOff) return acted ? 0 : outside_ok_ ? 1 : min_in_ + 1 + out_after_;
    const int64_t out = std::max(boundary_distance(g_, cell), h - 1) + 1;
    if (acted) return out;
    const int64_t man =
        std::abs(g_.row(cell) - g_.row(req_.cell)) + std::abs(g_.col(cell) - g_.col(req_.cell));
    int64_t rest = std::max<int64_t>({man - 1, std::abs(h - stand_height_), 0}) + 1 + out_after_;
    if (outside_ok_) rest = std::min(rest, out + 1);
    return rest;
  }
  int64_t heuristic(const Node& n) const {
    return heuristic(n.cell, n.cell == kOff ? 0 : height(n.cell, n.time, n.acted), n.acted);
  }
  // A lower bound for entering boundary cell b at any time: it is at most
  // one block high when a robot steps onto it.
  int64_t entry_heuristic(int32_t b) const {
    return heuristic(b, std::min(1, stand_height_), false);
  }
  // States after the world goes quiet are merged across time: arriving
  // earlier at a static world is never worse.
  uint64_t key(const Node& n) const {
    const int64_t layer = std::min(n.time, quiet_) - t0_;
    return (static_cast<uint64_t>(layer) * 2 + static_cast<uint64_t>(n.acted)) *
               static_cast<uint64_t>(g_.cells() + 1) +
           static_cast<uint64_t>(n.cell + 1);
  }
  // Costs are lexicographic: the time the robot is back first, then the
  // ticks it spends on the grid, so that it waits in the reservoir, where it
  // blocks nobody, rather than on a cell.
  void push(Node n) {
    const auto parent_on_grid = n.parent >= 0 ? nodes_[n.parent].on_grid : 0;
    const bool was_on = n.parent >= 0 && nodes_[n.parent].cell != kOff;
    n.on_grid = parent_on_grid + (was_on ? 1 : 0);
    auto [b, fresh] = seen_.find_or_insert(key(n));
    if (!fresh && (b->closed || std::pair(b->time, b->on_grid) <= std::pair(n.time, n.on_grid)))
      return;
    b->time = n.time;
    b->on_grid = n.on_grid;
    nodes_.push_back(n);
    const int64_t f = (n.time - t0_) + heuristic(n);
    open_.emplace(f, n.on_grid, -n.time, static_cast<int32_t>(nodes_.size() - 1));
  }
  void expand(int32_t id, const Node& n) {
    const int64_t t = n.time;
    if (n.cell == kOff) {
      if (t < quiet_) push(Node{t + 1, kOff, id, n.acted, Step::Wait});
      if (!n.acted && outside_ok_ && can_act(0, t)) push(Node{t + 1, kOff, id, 1, Step::Act});
      // Entering is generated lazily, best boundary cell first: an
      // off-grid state has as many successors as the boundary has cells,
      // and the search needs only the first few.
      if (!entries_.empty()) push_cursor(Cursor{id, 0});
      return;
    }
    const int32_t here = height(n.cell, t, n.acted);
    if (free_at(n.cell, t + 1)) {
      push(Node{t + 1, n.cell, id, n.acted, Step::Wait});
      if (!n.acted && g_.adjacent(n.cell, req_.cell) && can_act(here, t))
        push(Node{t + 1, n.cell, id, 1, Step::Act});
    }
    if (g_.is_boundary(n.cell) && WorldEntry(here))
      push(Node{t + 1, kOff, id, n.acted, Step::Exit});
    int32_t nb[4];
    const int k = g_.neighbours(n.cell, nb);
    for (int i = 0; i < k; ++i) {
      const int32_t b = nb[i];
      if (std::abs(height(b, t, n.acted) - here) > 1 || !free_at(b, t + 1)) continue;
      const int32_t o = t_.occupant(b, t);  // swapping with o?
      if (o != kNobody && o != req_.robot && t_.occupant(n.cell, t + 1) == o) continue;
      push(Node{t + 1, b, id, n.acted, Step::Move});
    }
  }
  static bool WorldEntry(int32_t h) { return h <= 1; }

  struct Cursor {
    int32_t off_node;  // the off-grid state it enters from
    int32_t next;      // index into entries_
  };
  void push_cursor(Cursor c) {
    const Node& n = nodes_[c.off_node];
    const int64_t f = (n.time + 1 - t0_) + entry_heuristic(entries_[c.next]);
    cursors_.push_back(c);
    open_.emplace(f, n.on_grid, -(n.time + 1), -static_cast<int32_t>(cursors_.size()));
  }
  void enter_next(int32_t cursor) {
    const Cursor c = cursors_[cursor];
    const Node n = nodes_[c.off_node];
    const int32_t b = entries_[c.next];
    if (WorldEntry(height(b, n.time, n.acted)) && free_at(b, n.time + 1))
      push(Node{n.time + 1, b, c.off_node, n.acted, Step::Enter});
    if (c.next + 1 < static_cast<int32_t>(entries_.size())) push_cursor({c.off_node, c.next + 1});
  }

  PlannedTrip build(int32_t id, int64_t expansions) const {
    PlannedTrip trip;
    trip.end = nodes_[id].time;
    trip.expansions = expansions;
    for (int32_t i = id; nodes_[i].parent >= 0; i = nodes_[i].parent) {
      const Node& n = nodes_[i];
      const Node& p = nodes_[n.parent];
      ScheduleEvent e;
      e.tick = p.time;
      e.robot = req_.robot;
      switch (n.step) {
        case Step::Wait:
        case Step::Start: continue;
        case Step::Enter:
          e.action = RobotAction::Enter;
          e.cell = n.cell;
          e.carry = req_.op == Op::Add && !n.acted;
          break;
        case Step::Move:
          e.action = RobotAction::Move;
          e.cell = n.cell;
          break;
        case Step::Act:
          e.action = req_.op == Op::Add ? RobotAction::Place : RobotAction::Remove;
          e.cell = req_.cell;
          trip.action_tick = p.time;
          break;
        case Step::Exit: e.action = RobotAction::Exit; break;
      }
      trip.events.push_back(e);
    }
    std::reverse(trip.events.begin(), trip.events.end());
    return trip;
  }

  const Reservations& t_;
  const Grid& g_;
  TripRequest req_;
  int32_t delta_;
  bool outside_ok_ = false;
  int32_t best_nb_ = 0;
  int64_t min_in_ = 0;
  int32_t stand_height_ = 0;
  int64_t out_after_ = 0;
  int64_t action_from_ = 0;
  int64_t t0_ = 0;
  int64_t quiet_ = 0;
  std::vector<Node> nodes_;
  std::vector<int32_t> entries_;
  std::vector<Cursor> cursors_;
  SeenTable& seen_ = seen_table();
  using Entry = std::tuple<int64_t, int32_t, int64_t, int32_t>;  // f, on_grid, -time, node
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_;
};

}  // namespace

std::optional<PlannedTrip> plan_trip(const Reservations& table, const TripRequest& request,
                                     int64_t max_expansions, int64_t end_before) {
  Search search(table, request);
  // Leaving earlier than the action's first possible tick minus the
  // shortest walk in would only mean waiting on the grid.
  const int64_t start = request.evacuate()
                            ? request.earliest
                            : std::max(request.earliest, search.action_from() - search.walk_in());
  if (auto trip = search.run(start, max_expansions, end_before)) return trip;
  if (end_before != std::numeric_limits<int64_t>::max()) return std::nullopt;
  const int64_t quiet = std::max(request.earliest, table.quiet_from());
  auto trip = search.run(quiet, int64_t{1} << 40);
  if (trip) {
    trip->waited_for_quiet = true;
  }
  return trip;
}

void reserve_trip(Reservations& table, int32_t robot, const PlannedTrip& trip, int64_t start_time,
                  int32_t start_cell) {
  int32_t cell = start_cell;
  int64_t time = start_time;
  auto hold_until = [&](int64_t until) {  // the robot stays on `cell` for times [time, until]
    if (cell != kOff)
      for (; time <= until; ++time) table.reserve_position(robot, cell, time);
    time = until + 1;
  };
  for (const ScheduleEvent& e : trip.events) {
    hold_until(e.tick);
    switch (e.action) {
      case RobotAction::Enter:
      case RobotAction::Move: cell = e.cell; break;
      case RobotAction::Exit: cell = kOff; break;
      case RobotAction::Place: table.reserve_action(e.cell, e.tick, +1); break;
      case RobotAction::Remove: table.reserve_action(e.cell, e.tick, -1); break;
    }
  }
  hold_until(trip.end - 1);
  table.extend_quiet_from(trip.end);
}

}  // namespace termes::coordinator
