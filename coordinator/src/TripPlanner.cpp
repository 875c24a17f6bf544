#include "termes/coordinator/TripPlanner.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace termes::coordinator {

namespace {

constexpr int32_t kOff = -1;  // the robot is in the reservoir
enum class Step : int8_t { Start, Enter, Move, Act, Exit };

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

// A time range [from, to] in which a cell is free for the searching robot:
// nobody else stands on it and no block action is near it. Every height
// change on a cell makes the ticks around it unsafe, so a cell's height is
// constant over each of its safe intervals.
struct Interval {
  int64_t from;
  int64_t to;
  int32_t height;
};

// Safe intervals per cell for one search, kept from search to search (a
// stamp marks the cells computed in this one) so as not to allocate a vector
// per cell per trip.
class IntervalCache {
 public:
  void begin(int32_t cells) {
    if (lists_.size() < static_cast<size_t>(cells)) {
      lists_.resize(static_cast<size_t>(cells));
      stamps_.resize(static_cast<size_t>(cells), 0);
    }
    if (++stamp_ == 0) {
      std::fill(stamps_.begin(), stamps_.end(), 0);
      stamp_ = 1;
    }
  }
  /// The list for `cell`, and whether it is fresh (emptied, to be filled).
  std::pair<std::vector<Interval>&, bool> intervals(int32_t cell) {
    auto& list = lists_[static_cast<size_t>(cell)];
    if (stamps_[static_cast<size_t>(cell)] == stamp_) return {list, false};
    stamps_[static_cast<size_t>(cell)] = stamp_;
    list.clear();
    return {list, true};
  }
  std::vector<std::pair<int64_t, int64_t>> spans;  ///< free_times' output, reused

 private:
  std::vector<std::vector<Interval>> lists_;
  std::vector<uint32_t> stamps_;
  uint32_t stamp_ = 0;
};

IntervalCache& interval_cache() {
  static thread_local IntervalCache cache;
  return cache;
}

// Lower bounds on the ticks a trip still needs, by breadth-first search
// over (cell, height) for every height each cell can have from the search's
// start on (Reservations::height_range, and the target's height after the
// robot's own action). A walk meets only those heights, so a relaxed
// distance never exceeds a real one, and one move changes it by at most one,
// so the bound is consistent. Where ramps wind, it is much stronger than the
// Manhattan distance to the target: on Disney Hall the search expanded about
// 900 states per trip with that alone.
class RelaxedDistances {
 public:
  static constexpr int32_t kUnreachable = std::numeric_limits<int32_t>::max() / 4;

  /// Both bounds for a trip that acts on `target` (kOff: an evacuation,
  /// which only needs the way out) standing at `stand_height`, and whose
  /// action leaves the target at `after_height`.
  void compute(const Reservations& t, int64_t from, int32_t target, int32_t stand_height,
               int32_t after_height) {
    on_ = true;
    key_ = Key{t.heights_version(), from, target, stand_height, after_height};
    const Grid& g = t.grid();
    const int32_t cells = g.cells();
    lo_.resize(static_cast<size_t>(cells));
    hi_.resize(static_cast<size_t>(cells));
    offset_.resize(static_cast<size_t>(cells) + 1);
    offset_[0] = 0;
    for (int32_t c = 0; c < cells; ++c) {
      auto [lo, hi] = t.height_range(c, from);
      if (c == target) lo = std::min(lo, after_height), hi = std::max(hi, after_height);
      lo_[c] = lo;
      hi_[c] = hi;
      offset_[c + 1] = offset_[c] + (hi - lo + 1);
    }
    const auto states = static_cast<size_t>(offset_[cells]);
    cell_of_.resize(states);
    for (int32_t c = 0; c < cells; ++c)
      std::fill(cell_of_.begin() + offset_[c], cell_of_.begin() + offset_[c + 1], c);

    // Ticks to be off the grid: the exit from a boundary cell at most one
    // block high, after the moves there.
    after_.assign(states, kUnreachable);
    queue_.clear();
    for (int32_t c = 0; c < cells; ++c)
      if (g.is_boundary(c))
        for (int32_t v = lo_[c]; v <= std::min(hi_[c], 1); ++v) {
          after_[index(c, v)] = 1;
          queue_.push_back(index(c, v));
        }
    spread(g, after_, 0);
    before_.assign(states, kUnreachable);
    if (target == kOff) return;  // an evacuation has acted already

    // Ticks to have acted and be off the grid: from a standing state, the
    // action and then the way out. Sources in order of their value, so that
    // one pass over them and the queue settles every state in order.
    sources_.clear();
    int32_t nb[4];
    for (int i = 0, k = g.neighbours(target, nb); i < k; ++i)
      if (const int32_t s = at(after_, nb[i], stand_height); s < kUnreachable)
        sources_.emplace_back(s + 1, index(nb[i], stand_height));
    std::sort(sources_.begin(), sources_.end());
    queue_.clear();
    size_t head = 0;
    for (const auto& [d, st] : sources_) {
      // Settle what the queue has below d first; it grows in order too.
      while (head < queue_.size() && before_[queue_[head]] < d) relax(g, before_, queue_[head++]);
      if (d < before_[st]) {
        before_[st] = d;
        queue_.push_back(st);
      }
    }
    spread(g, before_, head);
  }
  /// What the bounds depend on: the heights, and the trip.
  struct Key {
    uint64_t heights = 0;
    int64_t from = 0;
    int32_t target = 0, stand_height = 0, after_height = 0;
    bool operator==(const Key&) const = default;
  };
  bool holds(const Key& k) const { return on_ && key_ == k; }
  int32_t after(int32_t cell, int32_t h) const { return on_ ? at(after_, cell, h) : 0; }
  int32_t before(int32_t cell, int32_t h) const { return on_ ? at(before_, cell, h) : 0; }

 private:
  size_t index(int32_t c, int32_t v) const {
    return static_cast<size_t>(offset_[c] + (v - lo_[c]));
  }
  int32_t at(const std::vector<int32_t>& d, int32_t c, int32_t v) const {
    return v < lo_[c] || v > hi_[c] ? kUnreachable : d[index(c, v)];
  }
  // Breadth-first from the queue's entries from `head` on.
  void spread(const Grid& g, std::vector<int32_t>& d, size_t head) {
    while (head < queue_.size()) relax(g, d, queue_[head++]);
  }
  void relax(const Grid& g, std::vector<int32_t>& d, size_t st) {
    const int32_t c = cell_of_[st];
    const int32_t v = lo_[c] + static_cast<int32_t>(st - static_cast<size_t>(offset_[c]));
    int32_t nb[4];
    for (int i = 0, k = g.neighbours(c, nb); i < k; ++i) {
      const int32_t y = nb[i];
      for (int32_t w = std::max(lo_[y], v - 1); w <= std::min(hi_[y], v + 1); ++w)
        if (const size_t s = index(y, w); d[s] > d[st] + 1) {
          d[s] = d[st] + 1;
          queue_.push_back(s);
        }
    }
  }

  bool on_ = false;
  Key key_;
  std::vector<int32_t> lo_, hi_, offset_, cell_of_, after_, before_;
  std::vector<size_t> queue_;
  std::vector<std::pair<int32_t, size_t>> sources_;
};

// A convoy's what-ifs search the same trip on the same heights again and
// again (only who stands where differs), so the last few bounds are kept.
const RelaxedDistances& relaxed_distances(const Reservations& t, int64_t from, int32_t target,
                                          int32_t stand_height, int32_t after_height) {
  constexpr size_t kKept = 4;
  static thread_local std::array<RelaxedDistances, kKept> kept;
  static thread_local std::array<uint64_t, kKept> used{};
  static thread_local uint64_t clock = 0;
  const RelaxedDistances::Key key{t.heights_version(), from, target, stand_height, after_height};
  size_t slot = 0;
  for (size_t i = 0; i < kKept; ++i) {
    if (kept[i].holds(key)) {
      used[i] = ++clock;
      return kept[i];
    }
    if (used[i] < used[slot]) slot = i;
  }
  used[slot] = ++clock;
  kept[slot].compute(t, from, target, stand_height, after_height);
  return kept[slot];
}

// An open-list entry (f, on_grid, -time, node) packed into two words, so
// that the heap compares two integers rather than a tuple of four: times are
// relative to the search's start and fit in 32 bits, as do f and on_grid.
struct OpenKey {
  uint64_t hi;  // f, on_grid
  uint64_t lo;  // ~time, node + 1
  OpenKey(int64_t f, int32_t on_grid, int64_t relative_time, int32_t node)
      : hi(static_cast<uint64_t>(f) << 32 | static_cast<uint32_t>(on_grid)),
        lo(static_cast<uint64_t>(0xFFFFFFFFu - static_cast<uint32_t>(relative_time)) << 32 |
           static_cast<uint32_t>(node + 1)) {}
  int64_t f() const { return static_cast<int64_t>(hi >> 32); }
  int32_t node() const { return static_cast<int32_t>(lo & 0xFFFFFFFFu) - 1; }
  bool operator>(const OpenKey& o) const { return hi != o.hi ? hi > o.hi : lo > o.lo; }
};

std::vector<OpenKey>& open_list() {
  static thread_local std::vector<OpenKey> list;
  return list;
}

struct Node {
  int64_t time;  ///< arrival: the robot is here at the start of tick `time`
  int64_t from;  ///< the safe interval it arrived in: [from, until]
  int64_t until;
  int32_t cell;
  int32_t parent;
  int8_t acted;
  Step step;
  int32_t on_grid = 0;  ///< ticks spent on the grid so far: the tie-breaking cost
  int32_t height = -1;  ///< the robot's height there, if known when made
};

std::vector<Node>& node_list() {
  static thread_local std::vector<Node> list;
  return list;
}

// Safe-interval path planning (Phillips and Likhachev, 2011) over (cell or
// reservoir, safe interval, acted yet): a state is reached at the earliest
// time of its interval, and waiting is folded into the transitions, so a
// trip that waits a hundred ticks for a busy lane costs as many states as
// the lane has gaps, not a hundred layers of the grid. Earliest arrival is
// optimal per state, since the robot can always wait out the rest of an
// interval where it is.
class Search {
 public:
  Search(const Reservations& table, const TripRequest& req)
      : t_(table),
        g_(table.grid()),
        req_(req),
        delta_(req.evacuate()      ? 0
               : req.op == Op::Add ? 1
                                   : -1),
        promised_(req.act_at >= 0) {
    int32_t nb[4];
    const int k = g_.neighbours(req.cell, nb);
    best_nb_ = g_.rows + g_.cols;
    for (int i = 0; i < k; ++i) best_nb_ = std::min(best_nb_, boundary_distance(g_, nb[i]));
    // Nobody else touches the target from action_from_ on (or, with the
    // action promised, everyone planned around it then), so the height the
    // robot must stand at is known now: level with it to add, one below to
    // remove.
    action_from_ = promised_ ? req.act_at : table.last_use(req.cell) + 1;
    const int32_t target_height = table.height(req.cell, action_from_);
    stand_height_ = req.evacuate() ? 0 : req.op == Op::Add ? target_height : target_height - 1;
    target_free_ = table.occupant(req.cell, action_from_) == kNobody &&
                   table.occupant(req.cell, action_from_ + 1) == kNobody &&
                   (req.op == Op::Add || target_height >= 1);
    outside_ok_ = g_.is_boundary(req.cell) && stand_height_ == 0;
    // Climbing to the standing height takes a move per block past the first.
    const int32_t climb = std::max(best_nb_, stand_height_ - 1);
    min_in_ = outside_ok_ ? 0 : 1 + climb;
    out_after_ = climb + 1;
    // A block action from the reservoir side needs no walk at all, so the
    // whole-grid search for bounds would cost more than it could save.
    if (!outside_ok_)
      relaxed_ = &relaxed_distances(table, req.earliest, req.evacuate() ? kOff : req.cell,
                                    stand_height_, target_height + delta_);
    // Entries in order of the least a trip through them can still need:
    // the reservoir's successors are generated lazily in that order (see
    // expand_entries), since most of a large workspace's boundary is never
    // worth stepping onto.
    for (int32_t c = 0; c < g_.cells(); ++c)
      if (g_.is_boundary(c))
        entries_.emplace_back(std::min(heuristic_before(c, 0), heuristic_before(c, 1)), c);
    std::sort(entries_.begin(), entries_.end());
  }

  std::optional<PlannedTrip> run(int64_t start, int64_t max_expansions,
                                 int64_t end_before = std::numeric_limits<int64_t>::max()) {
    nodes_.clear();
    seen_.clear();
    open_.clear();
    t0_ = start;
    end_before_ = end_before;
    scratch_.begin(g_.cells());
    back_from_ = action_from_ + (outside_ok_ ? 1 : 1 + out_after_);
    if (!outside_ok_ && !req_.evacuate()) {
      // The robot acts standing on a neighbour at its height, through the
      // tick of the action and the tick after, in one safe interval there,
      // and then still has to get off the grid from there: where the robot
      // before it stands on the way, the target's last use alone bounded a
      // trip by 10 ticks too few and the search widened over all of them.
      back_from_ = kForever;
      int32_t nb[4];
      for (int i = 0, k = g_.neighbours(req_.cell, nb); i < k; ++i)
        for (const Interval& iv : intervals(nb[i])) {
          if (promised_ && iv.from > action_from_) break;
          const int64_t tick = std::max(action_from_, iv.from);
          if (iv.height == stand_height_ && tick < iv.to) {
            back_from_ = std::min(back_from_, tick + 1 + heuristic_after(nb[i], stand_height_));
            break;
          }
        }
    }
    if (req_.evacuate()) {
      // The robot stands on its cell now; it has that cell until someone
      // else is promised it, or must leave at once.
      int64_t until = start;
      for (const Interval& iv : intervals(req_.start_cell))
        if (iv.from <= start && start <= iv.to) until = iv.to;
      push(Node{start, start, until, req_.start_cell, -1, 1, Step::Start});
    } else {
      push(Node{start, start, kForever, kOff, -1, 0, Step::Start});
    }
    int64_t expansions = 0;
    while (!open_.empty()) {
      std::pop_heap(open_.begin(), open_.end(), std::greater<>());
      const OpenKey top = open_.back();
      open_.pop_back();
      const int64_t f = top.f();
      const int32_t id = top.node();
      // Every trip left ends at f or later: none beats the bound.
      if (f + t0_ >= end_before) return std::nullopt;
      if (id == kEntries) {
        expand_entries();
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
  static constexpr int64_t kForever = std::numeric_limits<int64_t>::max() / 4;

  // What the robot's own action adds to the table's heights: nothing if
  // the table counts it already.
  int32_t own_delta(int32_t cell, bool acted) const {
    return acted && !promised_ && cell == req_.cell ? delta_ : 0;
  }
  // The safe intervals of `cell` from t0_ on, computed once per search.
  const std::vector<Interval>& intervals(int32_t cell) {
    auto [out, fresh] = scratch_.intervals(cell);
    if (!fresh) return out;
    t_.free_times(cell, t0_, req_.robot, scratch_.spans);
    for (const auto& [from, to] : scratch_.spans)
      out.push_back(Interval{from, std::min(to, kForever), t_.height(cell, from)});
    return out;
  }
  // Ticks still needed at least, from `cell` at height `h`: every move
  // changes the height by at most one, and the exit is at height <= 1.
  // Consistent, since a move changes each term by at most one.
  // Before the action, also: the robot cannot be back before back_from_
  // (the earliest it can act, from where, and its way off from there).
  // That term falls by one per tick, so it is consistent too, and it keeps
  // the search from wandering while the target or its neighbours are busy.
  int64_t heuristic(int32_t cell, int32_t h, bool acted, int64_t time) const {
    if (acted) return heuristic_after(cell, h);
    const int64_t wait = back_from_ - time;
    return std::max(wait, heuristic_before(cell, h));
  }
  int64_t heuristic_after(int32_t cell, int32_t h) const {
    if (cell == kOff) return 0;
    return std::max<int64_t>(std::max(boundary_distance(g_, cell), h - 1) + 1,
                             relaxed_ ? relaxed_->after(cell, h) : 0);
  }
  int64_t heuristic_before(int32_t cell, int32_t h) const {
    if (cell == kOff) return outside_ok_ ? 1 : min_in_ + 1 + out_after_;
    const int64_t man =
        std::abs(g_.row(cell) - g_.row(req_.cell)) + std::abs(g_.col(cell) - g_.col(req_.cell));
    int64_t rest = std::max<int64_t>({man - 1, std::abs(h - stand_height_), 0}) + 1 + out_after_;
    if (outside_ok_) rest = std::min(rest, heuristic_after(cell, h) + 1);
    return std::max<int64_t>(rest, relaxed_ ? relaxed_->before(cell, h) : 0);
  }
  int32_t height_of(const Node& n) const {
    if (n.height >= 0) return n.height;
    return n.cell == kOff ? 0 : t_.height(n.cell, n.time) + own_delta(n.cell, n.acted);
  }
  // A state is a cell's safe interval (told apart by its start) and whether
  // the block action is done; the reservoir has one interval.
  uint64_t key(const Node& n) const {
    const int64_t layer = n.cell == kOff ? 0 : n.from - t0_;
    return (static_cast<uint64_t>(layer) * 2 + static_cast<uint64_t>(n.acted)) *
               static_cast<uint64_t>(g_.cells() + 1) +
           static_cast<uint64_t>(n.cell + 1);
  }
  // Costs are lexicographic: the time the robot is back first, then the
  // ticks it spends on the grid, so that it waits in the reservoir, where it
  // blocks nobody, rather than on a cell.
  void open(int64_t f, int32_t on_grid, int64_t time, int32_t node) {
    if (f >= (int64_t{1} << 31) || time - t0_ >= (int64_t{1} << 31))
      throw std::logic_error("trip search: more than 2^31 ticks ahead");
    open_.emplace_back(f, on_grid, time - t0_, node);
    std::push_heap(open_.begin(), open_.end(), std::greater<>());
  }
  // Always inlined: a Node passed by value through memory, built field by
  // field and read back in 16-byte words, stalled store forwarding on every
  // push (measured: the two hottest instructions of the search).
  [[gnu::always_inline]] void push(Node n) {
    if (n.parent >= 0) {
      const Node& p = nodes_[n.parent];
      n.on_grid = p.on_grid + (p.cell != kOff ? static_cast<int32_t>(n.time - p.time) : 0);
    }
    // A trip through this state ends at f or later: if that cannot beat the
    // bound, the state need not be kept at all.
    n.height = height_of(n);
    const int64_t h = heuristic(n.cell, n.height, n.acted, n.time);
    if (h >= RelaxedDistances::kUnreachable) return;  // no way on from here, on any heights
    if (promised_ && !n.acted && too_late(n)) return;
    const int64_t f = (n.time - t0_) + h;
    if (f + t0_ >= end_before_) return;
    auto [b, fresh] = seen_.find_or_insert(key(n));
    if (!fresh && (b->closed || std::pair(b->time, b->on_grid) <= std::pair(n.time, n.on_grid)))
      return;
    b->time = n.time;
    b->on_grid = n.on_grid;
    nodes_.push_back(n);
    open(f, n.on_grid, n.time, static_cast<int32_t>(nodes_.size() - 1));
  }
  // True if the robot cannot be where it acts from by the promised tick: a
  // move changes the height by at most one and the row or column by one.
  // A trip that cannot keep its promise then fails without searching the
  // states it would reach too late. (From the reservoir side it acts
  // off the grid, where the walk to the target does not bound it.)
  bool too_late(const Node& n) const {
    if (n.cell == kOff) return n.time > action_from_;
    if (outside_ok_) return false;
    const int64_t man =
        std::abs(g_.row(n.cell) - g_.row(req_.cell)) + std::abs(g_.col(n.cell) - g_.col(req_.cell));
    const int64_t climb = std::abs(n.height - stand_height_);
    return n.time + std::max<int64_t>(man - 1, climb) > action_from_;
  }
  // The earliest tick >= `tick` at which the robot, standing at
  // `stand_height`, may do its block action: the target is at its final
  // height from action_from_ on, and nobody else is promised it.
  int64_t act_tick(int32_t stand_height, int64_t tick) const {
    if (!target_free_ || stand_height != stand_height_) return kForever;
    if (promised_) return tick <= action_from_ ? action_from_ : kForever;
    return std::max(tick, action_from_);
  }
  // Into every safe interval of `to` that the robot, at `to` from tick
  // `earliest` + 1 and at its current place until `until` + 1, can reach.
  template <typename Legal>
  void step_into(int32_t id, const Node& n, int32_t to, Step step, int64_t earliest, int64_t until,
                 Legal legal) {
    const std::vector<Interval>& ivs = intervals(to);
    // Intervals are disjoint and in order: skip those over before
    // earliest + 1 at once, as a lane's cells have one per robot passing.
    for (auto it = std::partition_point(ivs.begin(), ivs.end(),
                                        [&](const Interval& iv) { return iv.to < earliest + 1; });
         it != ivs.end(); ++it) {
      const Interval& iv = *it;
      if (iv.from > until + 1) break;
      const int64_t tick = std::max(earliest, iv.from - 1);
      // A cell's height is fixed through each of its safe intervals.
      const int32_t height = iv.height + own_delta(to, n.acted);
      if (tick > until || !legal(height, tick)) continue;
      push(Node{tick + 1, iv.from, iv.to, to, id, n.acted, step, 0, height});
    }
  }
  void expand(int32_t id, const Node& n) {
    const int64_t t = n.time;
    if (n.cell == kOff) {
      if (!n.acted && outside_ok_) {
        const int64_t tick = act_tick(0, t);
        if (tick < kForever) push(Node{tick + 1, t0_, kForever, kOff, id, 1, Step::Act});
      }
      entry_parent_ = id;
      entry_next_ = 0;
      push_entries();
      return;
    }
    const int32_t here = height_of(n);
    if (!n.acted && g_.adjacent(n.cell, req_.cell)) {
      // The robot stays on its cell through the action and the tick after.
      const int64_t tick = act_tick(here, t);
      if (tick < n.until) push(Node{tick + 1, n.from, n.until, n.cell, id, 1, Step::Act});
    }
    if (g_.is_boundary(n.cell) && here <= 1)
      push(Node{t + 1, t0_, kForever, kOff, id, n.acted, Step::Exit});
    int32_t nb[4];
    const int k = g_.neighbours(n.cell, nb);
    for (int i = 0; i < k; ++i) {
      const int32_t b = nb[i];
      step_into(id, n, b, Step::Move, t, n.until, [&](int32_t h, int64_t tick) {
        if (std::abs(h - here) > 1) return false;
        // Swapping places with whoever leaves b for this cell? Nobody else
        // can come here while this cell's safe interval lasts.
        if (tick + 1 <= n.until) return true;
        const int32_t o = t_.occupant(b, tick);
        return o == kNobody || o == req_.robot || t_.occupant(n.cell, tick + 1) != o;
      });
    }
  }

  // Partial expansion of the reservoir (Yoshizumi et al., 2000): one open
  // entry stands for the boundary cells not yet stepped onto, keyed by the
  // least f any of them can have. Every state it would generate has at
  // least that f, so states still leave the open list in f order, and the
  // search finds the same trips while pushing only the entries it needs.
  void push_entries() {
    if (entry_next_ >= entries_.size() ||
        entries_[entry_next_].first >= RelaxedDistances::kUnreachable)
      return;
    const int64_t t = nodes_[entry_parent_].time;
    const int64_t f = (t + 1 - t0_) + entries_[entry_next_].first;
    if (f + t0_ < end_before_) open(f, 0, t + 1, kEntries);
  }
  void expand_entries() {
    const Node n = nodes_[entry_parent_];
    const int64_t least = entries_[entry_next_].first;
    for (; entry_next_ < entries_.size() && entries_[entry_next_].first == least; ++entry_next_)
      step_into(entry_parent_, n, entries_[entry_next_].second, Step::Enter, n.time, kForever,
                [](int32_t h, int64_t) { return h <= 1; });
    push_entries();
  }

  PlannedTrip build(int32_t id, int64_t expansions) const {
    PlannedTrip trip;
    trip.end = nodes_[id].time;
    trip.expansions = expansions;
    for (int32_t i = id; nodes_[i].parent >= 0; i = nodes_[i].parent) {
      const Node& n = nodes_[i];
      ScheduleEvent e;
      e.tick = n.time - 1;  // every action takes the tick before its arrival
      e.robot = req_.robot;
      switch (n.step) {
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
          trip.action_tick = e.tick;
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
  bool promised_;  // the action is in the table already, at req_.act_at
  bool outside_ok_ = false;
  bool target_free_ = true;
  int32_t best_nb_ = 0;
  int64_t min_in_ = 0;
  int32_t stand_height_ = 0;
  int64_t out_after_ = 0;
  int64_t action_from_ = 0;
  int64_t back_from_ = 0;  // no trip is back before this time (see run)
  int64_t end_before_ = std::numeric_limits<int64_t>::max();
  int64_t t0_ = 0;
  std::vector<Node>& nodes_ = node_list();
  std::vector<std::pair<int64_t, int32_t>> entries_;  // (least f from there, boundary cell)
  static constexpr int32_t kEntries = -1;             // the open entry for the entries not made
  size_t entry_next_ = 0;
  int32_t entry_parent_ = -1;
  IntervalCache& scratch_ = interval_cache();
  const RelaxedDistances* relaxed_ = nullptr;  // none for an action from the reservoir side
  SeenTable& seen_ = seen_table();
  std::vector<OpenKey>& open_ = open_list();  // a min-heap
};

// Safe-interval search reaches every state as early as possible, so a trip
// that must wait enters at once and waits on a cell, in everyone's way. Move
// each wait on the grid to the reservoir where the table allows: start the
// stretch of the trip before it later by as many ticks. The trip still ends
// at the same, earliest, time.
void defer_waits(const Reservations& table, const TripRequest& req, PlannedTrip& trip) {
  if (req.evacuate()) return;
  std::vector<ScheduleEvent>& ev = trip.events;
  size_t entered = 0;  // the Enter that began the current stretch on the grid
  for (size_t j = 1; j < ev.size(); ++j) {
    if (ev[j - 1].action == RobotAction::Exit) continue;
    if (ev[j - 1].action == RobotAction::Enter) entered = j - 1;
    const int64_t gap = ev[j].tick - ev[j - 1].tick - 1;
    if (ev[entered].action != RobotAction::Enter || gap <= 0) continue;
    for (int64_t shift = gap; shift > 0; --shift) {
      std::vector<ScheduleEvent> moved = ev;
      for (size_t i = entered; i < j; ++i) moved[i].tick += shift;
      if (trip_fits(table, req, moved)) {
        ev = std::move(moved);
        break;
      }
    }
  }
  for (const ScheduleEvent& e : ev)
    if (is_block_action(e.action)) trip.action_tick = e.tick;
}

}  // namespace

bool trip_fits(const Reservations& table, const TripRequest& req,
               const std::vector<ScheduleEvent>& events) {
  const Grid& g = table.grid();
  const bool promised = req.act_at >= 0;  // the table counts the action already
  const int32_t delta = req.evacuate() || promised ? 0 : req.op == Op::Add ? 1 : -1;
  bool acted = req.evacuate();
  int32_t pos = req.evacuate() ? req.start_cell : kOff;
  int64_t time = req.earliest;  // the robot is at pos from `time` on
  auto height = [&](int32_t cell, int64_t t) {
    return table.height(cell, t) + (acted && cell == req.cell ? delta : 0);
  };
  auto free_at = [&](int32_t cell, int64_t t) {
    const int32_t o = table.occupant(cell, t);
    return (o == kNobody || o == req.robot) && !table.acted_around(cell, t);
  };
  for (const ScheduleEvent& e : events) {
    if (e.tick < time) return false;
    if (pos != kOff)
      for (int64_t t = time; t <= e.tick; ++t)
        if (!free_at(pos, t)) return false;
    const int32_t here = pos == kOff ? 0 : height(pos, e.tick);
    switch (e.action) {
      case RobotAction::Enter:
        if (pos != kOff || !g.is_boundary(e.cell) || height(e.cell, e.tick) > 1) return false;
        pos = e.cell;
        break;
      case RobotAction::Move: {
        if (pos == kOff || !g.adjacent(pos, e.cell) || std::abs(height(e.cell, e.tick) - here) > 1)
          return false;
        const int32_t o = table.occupant(e.cell, e.tick);
        if (o != kNobody && o != req.robot && table.occupant(pos, e.tick + 1) == o) return false;
        pos = e.cell;
        break;
      }
      case RobotAction::Place:
      case RobotAction::Remove: {
        if (acted || e.cell != req.cell) return false;
        if (promised ? e.tick != req.act_at : e.tick <= table.last_use(req.cell)) return false;
        if (pos == kOff ? !g.is_boundary(req.cell) : !g.adjacent(pos, req.cell)) return false;
        const int32_t target = table.height(req.cell, e.tick);
        const bool add = e.action == RobotAction::Place;
        if (add != (req.op == Op::Add) || here != (add ? target : target - 1)) return false;
        if (table.occupant(req.cell, e.tick) != kNobody ||
            table.occupant(req.cell, e.tick + 1) != kNobody)
          return false;
        acted = true;
        break;
      }
      case RobotAction::Exit:
        if (pos == kOff || !g.is_boundary(pos) || here > 1) return false;
        pos = kOff;
        break;
    }
    time = e.tick + 1;
  }
  return pos == kOff && acted;
}

std::optional<PlannedTrip> plan_trip(const Reservations& table, const TripRequest& request,
                                     int64_t max_expansions, int64_t end_before) {
  Search search(table, request);
  const int64_t start = request.earliest;
  if (auto trip = search.run(start, max_expansions, end_before)) {
    defer_waits(table, request, *trip);
    return trip;
  }
  if (end_before != std::numeric_limits<int64_t>::max()) return std::nullopt;
  const int64_t quiet = std::max(request.earliest, table.quiet_from());
  auto trip = search.run(quiet, int64_t{1} << 40);
  if (trip) {
    trip->waited_for_quiet = true;
    defer_waits(table, request, *trip);
  }
  return trip;
}

void reserve_trip(Reservations& table, int32_t robot, const PlannedTrip& trip, int64_t start_time,
                  int32_t start_cell, bool action_promised) {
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
      case RobotAction::Place:
        if (!action_promised) table.reserve_action(e.cell, e.tick, +1);
        break;
      case RobotAction::Remove:
        if (!action_promised) table.reserve_action(e.cell, e.tick, -1);
        break;
    }
  }
  hold_until(trip.end - 1);
  table.extend_quiet_from(trip.end);
}

}  // namespace termes::coordinator
