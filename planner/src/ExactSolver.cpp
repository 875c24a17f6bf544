#include "termes/planner/ExactSolver.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <queue>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "termes/core/InputError.hpp"
#include "termes/planner/Workspace.hpp"

// The heuristic, and why it is admissible and consistent.
//
// Notation: t(x) is the target, h(x) the current height, and every cell has
// the interval I(x) = [lo(x), hi(x)] = [min(h, t), max(h, t)]. A cell that is
// at height v at some future moment still needs at least
// |h - t| + 2 * dist(v, I) operations (it must get from h to v and on to t).
// All heights stay in [0, H] (the search space). The heuristic is
//   max(base + 2 * E, max over cuts (S, k) of base + 2 * X(S, k)),
// base = sum_x |h(x) - t(x)|, and a max of consistent admissible heuristics
// is consistent and admissible, so each part is shown to be both.
//
// Part 1, E (cheap; every generated state gets it). An unfinished cell c
// (h(c) != t(c)) has a last operation still to come: the add from t(c)-1
// with the robot standing at exactly p = t(c)-1, or the remove from t(c)+1
// standing at exactly p = t(c). If p == 0 and c is a boundary cell the robot
// may stand outside: no requirement. Otherwise it stands on a neighbour n of
// c, reachable then, so there is a breadth-first path n = v0, ..., vk to a
// boundary cell of height <= 1 with steps of at most one block:
// h(vj) >= p - j, and k >= p - 1. Its first q = max(1, min(p, kMaxClimb))
// cells form a SIMPLE path with h(v0) = p exactly and h(vj) >= p - j, and cost
//   dist(p, I(v0)) + sum_{j>=1} max(0, p - j - hi(vj))
// more pairs of operations. R(c) is the minimum over neighbours n and simple
// paths; E = max_c R(c). Admissible: the extras of one path are on distinct
// cells. Consistent: an operation changes one cell x by one. If it is
// productive (|h - t| of x falls) it only shrinks I(x), so no path cost falls,
// except that c = x may finish and leave the max; but then the robot stands
// where the operation needs it, so the real path costs 0 and R(x) was 0.
// If it is unproductive (|h - t| of x rises) it widens I(x) by one, so each
// term naming x falls by at most 1, a simple path names x once, and every
// path cost, min and max falls by at most 1: the total falls by at most
// -1 + 2 = 1.
//
// Part 2, X (evaluated when a state is first popped; lazy A*). For a level
// k >= 2 let S be a set of cells with t >= k (all of them, or one
// 4-connected component). S is complete in a state when every cell of S has
// h >= k. Take a plan from a state s where S is incomplete: at the goal S is
// complete, so the plan has a last move that completes S, an add on some
// c in S from k-1 to k, from a pre-state r with r(c) = k-1, r(x) >= k for
// the rest of S, and a reachable neighbour n of c with r(n) = k-1. Each
// operation changes the L1 distance to the target by one, so the plan has
// at least |s - r|_1 + 1 + |r + e_c - t|_1 operations. Minimising over all
// such r (a fixed set of states, whatever s is) gives
//   Phi(s) = base(s) + 2 * X(s),
//   X(s) = min over c in S, simple paths n = v0 .. vm to a boundary cell of
//          height <= 1 with steps of at most one block, v0 at k-1, the
//          other cells of S at >= k on the path, c at k-1 if on it, of
//          dist(k-1, I(c)) + sum over path cells x != c of dist(h_r(x), I(x))
// (cells off the path sit anywhere in their interval for free, which meets
// every constraint since hi >= t >= k on S). Phi is admissible (the bound
// above), and consistent: Phi(s) is a minimum over a fixed set of functions
// 1 + |s - r|_1 + |r + e_c - t|_1, each of which changes by at most one per
// move; the move that completes S starts from a state of that very set, so
// Phi falls to at most 1 + base of the completed state; once S is complete
// the part is just base, and base never falls by more than one.
//
// X is computed exactly. A path through c can be shortcut to n, c, ...
// (n and c are adjacent and both at k-1; the cells cut out go back into
// their intervals for free), so every candidate path either avoids c or
// steps from n onto c and on from a neighbour of c. One Dijkstra over
// (cell, height) with all of S at >= k, c not special, gives walk costs that
// bound both kinds from below for every c; when the best walk for c is a
// simple path avoiding c (and n) it is realisable, so the bound is exact.
// Otherwise a Dijkstra for c alone gives the best walk, and if that is not
// simple either, a depth-first search over simple paths, pruned by the walk
// costs, finds the simple optimum. (Should that search pass kMaxDfsNodes
// nodes, the walk bound is used instead: still admissible, perhaps not
// consistent. The search reopens states anyway, so optimality rests on
// admissibility alone.)
//
// Both parts are invariant under the symmetries of the workspace that fix
// the target, so evaluating them on the canonical representative of a class
// of mirror images changes nothing.

namespace termes::planner {
namespace {

constexpr int32_t kInf = std::numeric_limits<int32_t>::max() / 4;
/// Longest climbing path the heuristic follows (keeps it polynomial for tall
/// towers; truncation keeps it admissible and consistent).
constexpr int32_t kMaxClimb = 6;
/// Pops of the open list between clock readings.
constexpr int64_t kClockEvery = 256;
/// "Nothing to queue" for a successor that brings no better path.
constexpr size_t kNoPush = std::numeric_limits<size_t>::max();
/// Largest workspace the solver takes on, whatever the options say: the
/// state space grows as (H+1)^cells, so anything near this is hopeless anyway.
constexpr int64_t kMaxWorkspaceCells = 256;
/// Most nodes one simple-path search of the heuristic may visit.
constexpr int64_t kMaxDfsNodes = 200'000;

/// Packs heights of at most `max_value` into 64-bit words, a fixed number of
/// bits per cell, never straddling a word.
class KeyCodec {
 public:
  KeyCodec(int32_t cells, int32_t max_value) {
    bits_ = std::max(1, static_cast<int32_t>(std::bit_width(static_cast<uint32_t>(max_value))));
    per_word_ = 64 / bits_;
    words_ = std::max(1, (cells + per_word_ - 1) / per_word_);
    cells_ = cells;
  }
  int32_t words() const { return words_; }
  /// Word w of the key of the heights h[order[p]] at positions p (order =
  /// nullptr: h itself).
  uint64_t word(const int32_t* h, const int32_t* order, int32_t w) const {
    const int32_t first = w * per_word_, last = std::min(cells_, first + per_word_);
    uint64_t acc = 0;
    auto shift = 0u;
    for (int32_t p = first; p < last; ++p, shift += static_cast<uint32_t>(bits_))
      acc |= static_cast<uint64_t>(order != nullptr ? h[order[p]] : h[p]) << shift;
    return acc;
  }
  void encode(const int32_t* h, uint64_t* key) const {
    for (int32_t w = 0; w < words_; ++w) key[w] = word(h, nullptr, w);
  }
  void decode(const uint64_t* key, int32_t* h) const {
    const uint64_t mask = (uint64_t{1} << static_cast<uint32_t>(bits_)) - 1;
    for (int32_t c = 0; c < cells_; ++c) {
      const auto shift = static_cast<uint32_t>((c % per_word_) * bits_);
      h[c] = static_cast<int32_t>((key[c / per_word_] >> shift) & mask);
    }
  }

 private:
  int32_t bits_ = 1;
  int32_t per_word_ = 64;
  int32_t words_ = 1;
  int32_t cells_ = 0;
};

/// Open-addressing hash set of packed keys; states are numbered in order of
/// insertion and their keys live in one flat array.
class StateTable {
 public:
  explicit StateTable(int32_t words) : words_(words), slots_(1024, -1), mask_(1023) {}

  /// The state's number, and whether it was new. `key` must not point into
  /// the table.
  std::pair<int32_t, bool> find_or_insert(const uint64_t* key) {
    if ((count_ + 1) * 2 > slots_.size()) grow();
    size_t i = static_cast<size_t>(hash(key)) & mask_;
    for (;;) {
      const int32_t s = slots_[i];
      if (s < 0) {
        slots_[i] = static_cast<int32_t>(count_);
        keys_.insert(keys_.end(), key, key + words_);
        return {static_cast<int32_t>(count_++), true};
      }
      if (std::equal(key, key + words_, this->key(s))) return {s, false};
      i = (i + 1) & mask_;
    }
  }
  const uint64_t* key(int32_t s) const {
    return keys_.data() + static_cast<size_t>(s) * static_cast<size_t>(words_);
  }
  size_t size() const { return count_; }

 private:
  uint64_t hash(const uint64_t* key) const {
    uint64_t x = 0x243F6A8885A308D3ull;
    for (int32_t w = 0; w < words_; ++w) {
      x ^= key[w];
      x *= 0xBF58476D1CE4E5B9ull;
      x ^= x >> 31;
    }
    x *= 0x94D049BB133111EBull;
    return x ^ (x >> 29);
  }
  void grow() {
    std::vector<int32_t> old(slots_.size() * 2, -1);
    old.swap(slots_);
    mask_ = slots_.size() - 1;
    for (size_t s = 0; s < count_; ++s) {
      size_t i = static_cast<size_t>(hash(key(static_cast<int32_t>(s)))) & mask_;
      while (slots_[i] >= 0) i = (i + 1) & mask_;
      slots_[i] = static_cast<int32_t>(s);
    }
  }

  int32_t words_;
  std::vector<uint64_t> keys_;
  std::vector<int32_t> slots_;
  size_t mask_;
  size_t count_ = 0;
};

/// One entry of the open list; stale entries are skipped when popped.
struct OpenEntry {
  int32_t f;
  int32_t g;
  int32_t state;
};
/// Pops the smallest f, then the largest g, then the oldest state.
struct OpenOrder {
  bool operator()(const OpenEntry& a, const OpenEntry& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.state > b.state;
  }
};

/// A cut of part 2 of the heuristic: a set S of cells with targets >= level.
struct Cut {
  int32_t level = 0;
  std::vector<int32_t> cells;
  std::vector<uint8_t> member;  ///< per workspace cell
};

/// The workspace geometry the search needs, precomputed, and the heuristic.
class World {
 public:
  World(const Workspace& ws, int32_t tallest)
      : grid_(ws.grid),
        cells_(ws.cells()),
        tallest_(tallest),
        levels_(tallest + 1),
        target_(ws.target.data(), ws.target.data() + ws.cells()),
        boundary_(static_cast<size_t>(cells_)),
        nbr_(static_cast<size_t>(cells_) * 4),
        nbr_count_(static_cast<size_t>(cells_)),
        reach_(static_cast<size_t>(cells_)),
        queue_(static_cast<size_t>(cells_)),
        pred_(static_cast<size_t>(cells_)),
        lo_(static_cast<size_t>(cells_)),
        hi_(static_cast<size_t>(cells_)),
        on_path_(static_cast<size_t>(cells_)),
        dist_(static_cast<size_t>(cells_) * static_cast<size_t>(levels_)),
        succ_(dist_.size()),
        cost_(dist_.size()),
        is_start_(dist_.size()),
        max_dist_(cells_ * levels_ * tallest_),
        buckets_(static_cast<size_t>(max_dist_) + 1) {
    for (int32_t c = 0; c < cells_; ++c) {
      boundary_[static_cast<size_t>(c)] = grid_.is_boundary(c) ? 1 : 0;
      nbr_count_[static_cast<size_t>(c)] = grid_.neighbours(c, &nbr_[static_cast<size_t>(c) * 4]);
    }
    build_cuts();
  }

  int32_t cells() const { return cells_; }
  bool boundary(int32_t c) const { return boundary_[static_cast<size_t>(c)] != 0; }
  int nbr_count(int32_t c) const { return nbr_count_[static_cast<size_t>(c)]; }
  int32_t nbr(int32_t c, int k) const {
    return nbr_[static_cast<size_t>(c) * 4 + static_cast<size_t>(k)];
  }

  /// Breadth-first search from the boundary cells of height <= 1 (sources
  /// in index order); fills reachable() and the predecessor of each cell.
  void search(const int32_t* h) {
    std::fill(reach_.begin(), reach_.end(), uint8_t{0});
    size_t head = 0, tail = 0;
    for (int32_t c = 0; c < cells_; ++c) {
      if (boundary(c) && h[c] <= 1) {
        reach_[static_cast<size_t>(c)] = 1;
        pred_[static_cast<size_t>(c)] = -1;
        queue_[tail++] = c;
      }
    }
    while (head < tail) {
      const int32_t v = queue_[head++];
      for (int k = 0; k < nbr_count(v); ++k) {
        const int32_t w = nbr(v, k);
        if (reach_[static_cast<size_t>(w)] || std::abs(h[v] - h[w]) > 1) continue;
        reach_[static_cast<size_t>(w)] = 1;
        pred_[static_cast<size_t>(w)] = v;
        queue_[tail++] = w;
      }
    }
    order_length_ = tail;
  }
  bool reachable(int32_t c) const { return reach_[static_cast<size_t>(c)] != 0; }

  /// Whether the robot can put a block on / take one from c on heights h,
  /// after search(h).
  bool can_add(const int32_t* h, int32_t c) const { return can_work(h, c, h[c], +1); }
  bool can_remove(const int32_t* h, int32_t c) const {
    return h[c] >= 1 && can_work(h, c, h[c] - 1, -1);
  }

  /// The route for working on c standing at `stand`, after search(h): empty
  /// when the robot can stand outside, else a shortest path from an entry
  /// cell to the standing cell (entry first).
  std::vector<int32_t> route(const int32_t* h, int32_t c, int32_t stand, int32_t delta) const {
    if (stand == 0 && boundary(c)) return {};
    for (size_t i = 0; i < order_length_; ++i) {
      const int32_t v = queue_[i];
      if (h[v] != stand || !grid_.adjacent(v, c) || !exits_after(h, c, delta, v)) continue;
      std::vector<int32_t> path;
      for (int32_t u = v; u >= 0; u = pred_[static_cast<size_t>(u)]) path.push_back(u);
      std::reverse(path.begin(), path.end());
      return path;
    }
    throw std::logic_error("solve_optimal: no standing cell for a move the search made");
  }

  /// Part 1 of the heuristic only (see the top of this file).
  int32_t cheap_heuristic(const int32_t* h) {
    const int32_t base = intervals(h);
    return base + 2 * cell_bound(h);
  }
  /// Both parts.
  int32_t full_heuristic(const int32_t* h) {
    const int32_t base = intervals(h);
    int32_t extra = cell_bound(h);
    for (const Cut& cut : cuts_) extra = cut_bound(cut, h, extra);
    return base + 2 * extra;
  }

 private:
  // The robot must get back out once c has changed by delta: it fetches
  // every block from the reservoir, and ends off the grid.
  bool exits_after(const int32_t* h, int32_t c, int32_t delta, int32_t from) const {
    std::array<int32_t, kMaxWorkspaceCells> after{};
    std::array<uint8_t, kMaxWorkspaceCells> seen{};
    std::array<int32_t, kMaxWorkspaceCells> queue{};
    std::copy(h, h + cells_, after.begin());
    after[static_cast<size_t>(c)] += delta;
    size_t head = 0, tail = 0;
    queue[tail++] = from;
    seen[static_cast<size_t>(from)] = 1;
    while (head < tail) {
      const int32_t v = queue[head++];
      if (boundary(v) && after[static_cast<size_t>(v)] <= 1) return true;
      for (int k = 0; k < nbr_count(v); ++k) {
        const int32_t w = nbr(v, k);
        if (seen[static_cast<size_t>(w)] ||
            std::abs(after[static_cast<size_t>(v)] - after[static_cast<size_t>(w)]) > 1)
          continue;
        seen[static_cast<size_t>(w)] = 1;
        queue[tail++] = w;
      }
    }
    return false;
  }

  bool can_work(const int32_t* h, int32_t c, int32_t stand, int32_t delta) const {
    if (stand == 0 && boundary(c)) return true;
    for (int k = 0; k < nbr_count(c); ++k) {
      const int32_t n = nbr(c, k);
      if (h[n] == stand && reachable(n) && exits_after(h, c, delta, n)) return true;
    }
    return false;
  }

  /// For every level k >= 2: the cells with target >= k, and, when they fall
  /// apart, each 4-connected component on its own.
  void build_cuts() {
    for (int32_t k = tallest_; k >= 2; --k) {  // the top level first: it is usually the best
      Cut all;
      all.level = k;
      all.member.assign(static_cast<size_t>(cells_), 0);
      for (int32_t c = 0; c < cells_; ++c) {
        if (target_[static_cast<size_t>(c)] >= k) {
          all.cells.push_back(c);
          all.member[static_cast<size_t>(c)] = 1;
        }
      }
      if (all.cells.empty()) continue;
      std::vector<uint8_t> seen(static_cast<size_t>(cells_), 0);
      std::vector<Cut> parts;
      for (const int32_t start : all.cells) {
        if (seen[static_cast<size_t>(start)]) continue;
        Cut part;
        part.level = k;
        part.member.assign(static_cast<size_t>(cells_), 0);
        std::vector<int32_t> stack{start};
        seen[static_cast<size_t>(start)] = 1;
        while (!stack.empty()) {
          const int32_t v = stack.back();
          stack.pop_back();
          part.cells.push_back(v);
          part.member[static_cast<size_t>(v)] = 1;
          for (int j = 0; j < nbr_count(v); ++j) {
            const int32_t w = nbr(v, j);
            if (all.member[static_cast<size_t>(w)] && !seen[static_cast<size_t>(w)]) {
              seen[static_cast<size_t>(w)] = 1;
              stack.push_back(w);
            }
          }
        }
        std::sort(part.cells.begin(), part.cells.end());
        parts.push_back(std::move(part));
      }
      cuts_.push_back(std::move(all));
      if (parts.size() > 1)
        for (Cut& part : parts) cuts_.push_back(std::move(part));
    }
  }

  /// Fills lo_/hi_ and returns base = sum |h - t|.
  int32_t intervals(const int32_t* h) {
    int32_t base = 0;
    for (int32_t c = 0; c < cells_; ++c) {
      const int32_t t = target_[static_cast<size_t>(c)];
      base += std::abs(h[c] - t);
      lo_[static_cast<size_t>(c)] = std::min(h[c], t);
      hi_[static_cast<size_t>(c)] = std::max(h[c], t);
    }
    return base;
  }
  /// dist(v, I(x)).
  int32_t off(int32_t x, int32_t v) const {
    const int32_t lo = lo_[static_cast<size_t>(x)], hi = hi_[static_cast<size_t>(x)];
    return v < lo ? lo - v : (v > hi ? v - hi : 0);
  }

  /// Part 1: E = max over unfinished cells of R(c).
  int32_t cell_bound(const int32_t* h) {
    int32_t extra = 0;
    for (int32_t c = 0; c < cells_; ++c) {
      const int32_t t = target_[static_cast<size_t>(c)];
      if (h[c] == t) continue;
      const int32_t p = h[c] < t ? t - 1 : t;
      if (p == 0 && boundary(c)) continue;
      int32_t best = kInf;
      for (int k = 0; k < nbr_count(c) && best > extra; ++k) {
        const int32_t n = nbr(c, k);
        int32_t cost = off(n, p);
        if (cost >= best) continue;
        if (p >= 2) {
          on_path_[static_cast<size_t>(n)] = 1;
          cost += climb(n, p - 1, std::min(p, kMaxClimb) - 1, best - cost);
          on_path_[static_cast<size_t>(n)] = 0;
        }
        best = std::min(best, cost);
      }
      extra = std::max(extra, best);
    }
    return extra;
  }

  /// Least extra over simple paths continuing from v through `cells_left`
  /// more cells, the next at `level`, each level one lower; stops looking
  /// once a result below `bound` is impossible (returns >= bound then).
  int32_t climb(int32_t v, int32_t level, int32_t cells_left, int32_t bound) {
    if (cells_left <= 0 || level <= 0) return 0;
    int32_t best = bound;
    for (int k = 0; k < nbr_count(v) && best > 0; ++k) {
      const int32_t w = nbr(v, k);
      const auto wi = static_cast<size_t>(w);
      if (on_path_[wi]) continue;
      const int32_t here = std::max(0, level - hi_[wi]);
      if (here >= best) continue;
      on_path_[wi] = 1;
      const int32_t rest = climb(w, level - 1, cells_left - 1, best - here);
      on_path_[wi] = 0;
      best = std::min(best, here + rest);
    }
    return best;
  }

  /// The cost of path cell x at height v for the cut, or -1 if not allowed:
  /// cells of S at >= k, except the completing cell c at exactly k-1 (its
  /// cost is counted apart). c = -1: no completing cell (all of S at >= k).
  int32_t node_cost(const Cut& cut, int32_t c, int32_t x, int32_t v) const {
    const int32_t k = cut.level;
    if (x == c) return v == k - 1 ? 0 : -1;
    if (cut.member[static_cast<size_t>(x)]) return v >= k ? off(x, v) : -1;
    return off(x, v);
  }
  bool is_end(int32_t x, int32_t v) const { return v <= 1 && boundary(x); }

  /// Dijkstra backwards from the entry nodes (boundary cells at height <= 1)
  /// over (cell, height): dist_ = least walk cost from a node to an entry,
  /// the node's own cost included, succ_ = the next node. Values below
  /// `limit` are exact; the rest are >= limit.
  /// With `stop_at_start` (c >= 0 only) it stops at the first start node
  /// (c's neighbours at k-1) it settles and returns it, or -1; then only that
  /// node's distance and walk are meaningful.
  int32_t backward(const Cut& cut, int32_t c, int32_t limit, bool stop_at_start = false) {
    std::fill(dist_.begin(), dist_.end(), kInf);
    for (int32_t x = 0; x < cells_; ++x)
      for (int32_t v = 0; v < levels_; ++v)
        cost_[static_cast<size_t>(x * levels_ + v)] = node_cost(cut, c, x, v);
    // Dial's algorithm (integer node costs of at most H); only distances
    // below `top` are ever queued.
    const int32_t top = std::min(limit, max_dist_ + 1);
    int64_t pending = 0;
    int32_t found = -1, last_bucket = 0;
    if (stop_at_start) {
      for (int j = 0; j < nbr_count(c); ++j)
        is_start_[static_cast<size_t>(nbr(c, j) * levels_ + cut.level - 1)] = 1;
    }
    for (int32_t x = 0; x < cells_; ++x) {
      if (!boundary(x)) continue;
      for (int32_t v = 0; v <= std::min(1, tallest_); ++v) {
        const int32_t cost = node_cost(cut, c, x, v);
        if (cost < 0 || cost >= top) continue;
        const int32_t node = x * levels_ + v;
        dist_[static_cast<size_t>(node)] = cost;
        succ_[static_cast<size_t>(node)] = -1;
        buckets_[static_cast<size_t>(cost)].push_back(node);
        last_bucket = std::max(last_bucket, cost);
        ++pending;
      }
    }
    int32_t d = 0;
    for (; d < top && pending > 0 && found < 0; ++d) {
      std::vector<int32_t>& bucket = buckets_[static_cast<size_t>(d)];
      for (size_t i = 0; i < bucket.size(); ++i) {  // grows while we read it (cost-0 steps)
        const int32_t node = bucket[i];
        --pending;
        if (dist_[static_cast<size_t>(node)] != d) continue;
        if (is_start_[static_cast<size_t>(node)]) {
          found = node;
          break;
        }
        const int32_t x = node / levels_, v = node % levels_;
        for (int j = 0; j < nbr_count(x); ++j) {
          const int32_t y = nbr(x, j);
          for (int32_t u = std::max(0, v - 1); u <= std::min(tallest_, v + 1); ++u) {
            const auto yu = static_cast<size_t>(y * levels_ + u);
            const int32_t cost = cost_[yu];
            if (cost < 0) continue;
            const int32_t nd = d + cost;
            if (nd >= top || nd >= dist_[yu]) continue;
            dist_[yu] = nd;
            succ_[yu] = node;
            buckets_[static_cast<size_t>(nd)].push_back(y * levels_ + u);
            last_bucket = std::max(last_bucket, nd);
            ++pending;
          }
        }
      }
      bucket.clear();
    }
    if (found >= 0)  // stopped early: empty the buckets still holding nodes
      for (--d; d <= last_bucket; ++d) buckets_[static_cast<size_t>(d)].clear();
    if (stop_at_start) {
      for (int j = 0; j < nbr_count(c); ++j)
        is_start_[static_cast<size_t>(nbr(c, j) * levels_ + cut.level - 1)] = 0;
    }
    return found;
  }
  int32_t dist_at(int32_t x, int32_t v) const {
    return dist_[static_cast<size_t>(x * levels_ + v)];
  }

  /// Part 2 for one cut: max(floor, X), stopping early once X <= floor.
  ///
  /// One Dijkstra with every cell of S at >= k (no completing cell) bounds
  /// every c from below: a path for c either avoids c, and is a path of that
  /// graph, or (shortcut to) steps from the standing cell n straight onto c
  /// at k-1 and goes on from a neighbour of c. When the best such walk is a
  /// simple path that avoids c (and n), the bound is that path's cost, hence
  /// exact; otherwise a Dijkstra for c alone settles it.
  int32_t cut_bound(const Cut& cut, const int32_t* h, int32_t floor) {
    const int32_t k = cut.level;
    bool complete = true;
    for (const int32_t x : cut.cells) complete = complete && h[x] >= k;
    if (complete) return floor;

    backward(cut, -1, kInf);
    candidates_.clear();
    for (const int32_t c : cut.cells) {
      Candidate best{kInf, c, -1, -1};
      for (int j = 0; j < nbr_count(c); ++j) {
        const int32_t n = nbr(c, j);
        if (cut.member[static_cast<size_t>(n)]) continue;  // S stands at >= k
        const int32_t direct = dist_at(n, k - 1);
        if (direct < best.lower) best = {direct, c, n * levels_ + k - 1, -1};
        const int32_t stand = off(n, k - 1);
        for (int i = 0; i < nbr_count(c); ++i) {
          const int32_t y = nbr(c, i);
          if (y == n) continue;
          for (int32_t u = std::max(0, k - 2); u <= std::min(tallest_, k); ++u) {
            const int32_t via = dist_at(y, u);
            if (via < kInf && stand + via < best.lower) best = {stand + via, c, y * levels_ + u, n};
          }
        }
      }
      if (best.lower < kInf) {
        best.lower += off(c, k - 1);
        candidates_.push_back(best);
      }
    }
    std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
      return a.lower != b.lower ? a.lower < b.lower : a.cell < b.cell;
    });

    int32_t best = kInf;
    for (const Candidate& cand : candidates_) {
      if (cand.lower >= best) break;
      int32_t value = cand.lower;
      if (!walk_is_simple(cand.start, cand.cell, cand.stand))
        value = exact_for(cut, cand.cell, best);
      best = std::min(best, value);
      if (best <= floor) return floor;
    }
    return best >= kInf ? floor : best;
  }

  /// X for completing cell c alone (own cost included), or >= bound.
  int32_t exact_for(const Cut& cut, int32_t c, int32_t bound) {
    const int32_t own = off(c, cut.level - 1);
    if (own >= bound) return bound;
    const int32_t limit = bound - own;
    const int32_t start = backward(cut, c, limit, true);
    if (start < 0) return bound;  // no walk below the limit
    const int32_t walk = dist_[static_cast<size_t>(start)];
    if (walk_is_simple(start, -1, -1)) return own + walk;
    backward(cut, c, limit);
    return own + simple_min(cut, c, limit, walk);
  }

  /// Whether the walk from `start` along succ_ repeats no cell and avoids
  /// the cells `avoid1` and `avoid2` (-1 = none).
  bool walk_is_simple(int32_t start, int32_t avoid1, int32_t avoid2) {
    std::fill(on_path_.begin(), on_path_.end(), uint8_t{0});
    if (avoid1 >= 0) on_path_[static_cast<size_t>(avoid1)] = 1;
    if (avoid2 >= 0) on_path_[static_cast<size_t>(avoid2)] = 1;
    bool simple = true;
    for (int32_t node = start; node >= 0 && simple; node = succ_[static_cast<size_t>(node)]) {
      uint8_t& mark = on_path_[static_cast<size_t>(node / levels_)];
      simple = mark == 0;
      mark = 1;
    }
    std::fill(on_path_.begin(), on_path_.end(), uint8_t{0});
    return simple;
  }

  /// The least cost of a simple path for completing cell c, by depth-first
  /// search pruned with the walk distances of backward(cut, c, limit);
  /// `walk` (the walk minimum) is a lower bound that ends the search when
  /// reached. Returns >= limit when no simple path costs less than limit,
  /// and `walk` if the search would exceed kMaxDfsNodes.
  int32_t simple_min(const Cut& cut, int32_t c, int32_t limit, int32_t walk) {
    const int32_t k = cut.level;
    dfs_best_ = limit;
    dfs_nodes_ = 0;
    std::fill(on_path_.begin(), on_path_.end(), uint8_t{0});
    for (int j = 0; j < nbr_count(c) && dfs_best_ > walk && dfs_nodes_ <= kMaxDfsNodes; ++j) {
      const int32_t n = nbr(c, j);
      const int32_t cost = node_cost(cut, c, n, k - 1);
      if (cost < 0 || dist_at(n, k - 1) >= dfs_best_) continue;
      if (is_end(n, k - 1)) {
        dfs_best_ = std::min(dfs_best_, cost);
        continue;
      }
      on_path_[static_cast<size_t>(n)] = 1;
      dfs(cut, c, n, k - 1, cost, walk);
      on_path_[static_cast<size_t>(n)] = 0;
    }
    std::fill(on_path_.begin(), on_path_.end(), uint8_t{0});
    return dfs_nodes_ > kMaxDfsNodes ? walk : dfs_best_;
  }
  void dfs(const Cut& cut, int32_t c, int32_t x, int32_t v, int32_t g, int32_t walk) {
    if (++dfs_nodes_ > kMaxDfsNodes) return;
    for (int j = 0; j < nbr_count(x) && dfs_best_ > walk; ++j) {
      const int32_t y = nbr(x, j);
      if (on_path_[static_cast<size_t>(y)]) continue;
      for (int32_t u = std::max(0, v - 1); u <= std::min(tallest_, v + 1); ++u) {
        const int32_t cost = node_cost(cut, c, y, u);
        if (cost < 0 || g + dist_at(y, u) >= dfs_best_) continue;
        if (is_end(y, u)) {
          dfs_best_ = std::min(dfs_best_, g + cost);
          continue;
        }
        on_path_[static_cast<size_t>(y)] = 1;
        dfs(cut, c, y, u, g + cost, walk);
        on_path_[static_cast<size_t>(y)] = 0;
        if (dfs_best_ <= walk || dfs_nodes_ > kMaxDfsNodes) return;
      }
    }
  }

  Grid grid_;
  int32_t cells_;
  int32_t tallest_;
  int32_t levels_;
  std::vector<int32_t> target_;
  std::vector<uint8_t> boundary_;
  std::vector<int32_t> nbr_;
  std::vector<int> nbr_count_;
  std::vector<uint8_t> reach_;
  std::vector<int32_t> queue_;
  std::vector<int32_t> pred_;
  size_t order_length_ = 0;
  std::vector<int32_t> lo_, hi_;
  std::vector<uint8_t> on_path_;
  std::vector<Cut> cuts_;
  std::vector<int32_t> dist_, succ_, cost_;
  std::vector<uint8_t> is_start_;
  /// A lower bound for completing `cell`, from the walk that starts at node
  /// `start`; `stand` is the standing cell when the walk goes on from a
  /// neighbour of `cell` (-1 when it starts at the standing cell).
  struct Candidate {
    int32_t lower;
    int32_t cell;
    int32_t start;
    int32_t stand;
  };
  std::vector<Candidate> candidates_;
  /// No node costs more than H and a shortest walk repeats no node, so no
  /// distance exceeds cells * (H + 1) * H.
  int32_t max_dist_;
  std::vector<std::vector<int32_t>> buckets_;
  int32_t dfs_best_ = 0;
  int64_t dfs_nodes_ = 0;
};

/// Canonical keys modulo the symmetries of the workspace that fix the target
/// (mirrors, and for square workspaces rotations and transposes). The move
/// rules, the boundary and the goal are invariant under them, and so is the
/// heuristic, so A* over the classes is exact: one class per set of mirror
/// images, represented by its least key.
class Canonicaliser {
 public:
  Canonicaliser(const Workspace& ws, const KeyCodec& codec) : codec_(codec) {
    const int32_t L = ws.grid.rows, W = ws.grid.cols;
    const int32_t cells = ws.cells();
    const int32_t* t = ws.target.data();
    for (int s = 1; s < 8; ++s) {
      if (s >= 4 && L != W) break;
      std::vector<int32_t> image(static_cast<size_t>(cells));
      bool fixes_target = true;
      for (int32_t x = 0; x < cells && fixes_target; ++x) {
        int32_t r = ws.grid.row(x), c = ws.grid.col(x);
        if (s & 4) std::swap(r, c);  // transpose (square only)
        if (s & 1) c = W - 1 - c;
        if (s & 2) r = L - 1 - r;
        image[static_cast<size_t>(x)] = ws.grid.index(r, c);
        fixes_target = t[image[static_cast<size_t>(x)]] == t[x];
      }
      if (!fixes_target) continue;
      std::vector<int32_t> source(static_cast<size_t>(cells));  // the inverse permutation
      for (int32_t x = 0; x < cells; ++x)
        source[static_cast<size_t>(image[static_cast<size_t>(x)])] = x;
      sources_.push_back(std::move(source));
    }
    candidate_.resize(static_cast<size_t>(codec.words()));
  }
  /// The key of the class of heights h: the least key over the images,
  /// compared word by word, the first word most significant.
  void key(const int32_t* h, uint64_t* out) {
    codec_.encode(h, out);
    const int32_t words = codec_.words();
    for (const std::vector<int32_t>& source : sources_) {
      int32_t w = 0;
      for (; w < words; ++w) {
        candidate_[static_cast<size_t>(w)] = codec_.word(h, source.data(), w);
        if (candidate_[static_cast<size_t>(w)] != out[w]) break;
      }
      if (w == words || candidate_[static_cast<size_t>(w)] > out[w]) continue;
      out[w] = candidate_[static_cast<size_t>(w)];
      for (++w; w < words; ++w) out[w] = codec_.word(h, source.data(), w);
    }
  }

 private:
  const KeyCodec& codec_;
  std::vector<std::vector<int32_t>> sources_;  ///< per symmetry: position -> cell it shows
  std::vector<uint64_t> candidate_;
};

/// Applies the legal moves on heights h (after world.search(h)) in a fixed
/// order: cells in index order, add before remove. `visit(cell, remove)`
/// returns false to stop.
template <typename Visit>
void for_each_move(const World& world, const int32_t* h, int32_t tallest, Visit&& visit) {
  for (int32_t c = 0; c < world.cells(); ++c) {
    if (h[c] < tallest && world.can_add(h, c) && !visit(c, false)) return;
    if (world.can_remove(h, c) && !visit(c, true)) return;
  }
}

}  // namespace

ExactResult solve_optimal(const HeightMap& input, const ExactOptions& options) {
  ExactResult result;
  const int64_t input_cells = static_cast<int64_t>(input.size());
  if (input_cells > options.max_input_cells) {
    result.status = ExactStatus::TooLarge;
    result.message =
        fmt::format("too large: the input has {} cells ({}x{}), above max_input_cells = {}",
                    input_cells, input.rows(), input.cols(), options.max_input_cells);
    return result;
  }
  const int32_t tallest = input_cells == 0 ? 0 : input.maxCoeff();
  if (input_cells > 0 && input.minCoeff() < 0)
    throw InputError("structure", "negative height; heights must be non-negative integers");
  if (tallest > options.max_height) {
    result.status = ExactStatus::TooLarge;
    result.message = fmt::format("too large: a tower of height {} is above max_height = {}",
                                 tallest, options.max_height);
    return result;
  }

  const Workspace ws = compute_workspace(input);
  if (ws.cells() > kMaxWorkspaceCells) {
    result.status = ExactStatus::TooLarge;
    result.message = fmt::format(
        "too large: the workspace would have {} cells ({}x{}), above the exact solver's limit "
        "of {}",
        ws.cells(), ws.grid.rows, ws.grid.cols, kMaxWorkspaceCells);
    return result;
  }
  World world(ws, tallest);
  const int32_t cells = world.cells();
  const KeyCodec codec(cells, tallest);
  const int32_t words = codec.words();
  Canonicaliser canonical(ws, codec);
  const auto start_time = std::chrono::steady_clock::now();

  StateTable table(words);
  std::vector<int32_t> g, hval, parent;
  std::vector<uint8_t> closed, full;  // full: part 2 of the heuristic is in hval
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, OpenOrder> open;

  std::vector<int32_t> heights(static_cast<size_t>(cells), 0);
  std::vector<uint64_t> key(static_cast<size_t>(words)), next(static_cast<size_t>(words));
  codec.encode(heights.data(), key.data());
  table.find_or_insert(key.data());
  g.push_back(0);
  hval.push_back(world.cheap_heuristic(heights.data()));
  parent.push_back(-1);
  closed.push_back(0);
  full.push_back(0);
  open.push({hval[0], 0, 0});

  int32_t goal = -1;
  const auto give_up = [&](std::string why) {
    result.status = ExactStatus::OutOfBudget;
    result.message = fmt::format("out of budget: {} ({} states expanded, {} generated)", why,
                                 result.expanded, table.size());
    return result;
  };
  constexpr size_t kMaxStates = static_cast<size_t>(std::numeric_limits<int32_t>::max()) - 1;

  int64_t pops = 0;
  while (!open.empty()) {
    const OpenEntry top = open.top();
    open.pop();
    const auto si = static_cast<size_t>(top.state);
    if (closed[si] || top.g != g[si]) continue;  // stale
    if (hval[si] == 0) {                         // only the target has heuristic 0
      goal = top.state;
      break;
    }
    if (pops++ % kClockEvery == 0) {
      const std::chrono::duration<double> spent = std::chrono::steady_clock::now() - start_time;
      if (spent.count() >= options.time_limit_seconds)
        return give_up(
            fmt::format("reached time_limit_seconds = {:g}", options.time_limit_seconds));
    }
    std::copy(table.key(top.state), table.key(top.state) + words, key.begin());
    codec.decode(key.data(), heights.data());
    if (!full[si]) {  // lazy A*: the expensive part on first pop, then requeue if it grew
      full[si] = 1;
      const int32_t h_full = world.full_heuristic(heights.data());
      if (h_full > hval[si]) {
        hval[si] = h_full;
        open.push({top.g + h_full, top.g, top.state});
        continue;
      }
    }
    if (result.expanded >= options.max_expansions)
      return give_up(fmt::format("reached max_expansions = {}", options.max_expansions));
    if (table.size() + static_cast<size_t>(2 * cells) > kMaxStates)
      return give_up("the state table is full");
    closed[si] = 1;
    ++result.expanded;

    world.search(heights.data());
    const int32_t g_next = top.g + 1;
    for_each_move(world, heights.data(), tallest, [&](int32_t c, bool remove) {
      int32_t& hc = heights[static_cast<size_t>(c)];
      hc += remove ? -1 : 1;
      canonical.key(heights.data(), next.data());
      const auto [s, inserted] = table.find_or_insert(next.data());
      auto ni = static_cast<size_t>(s);
      if (inserted) {
        g.push_back(g_next);
        hval.push_back(world.cheap_heuristic(heights.data()));
        parent.push_back(top.state);
        closed.push_back(0);
        full.push_back(0);
      } else if (g_next < g[ni]) {
        g[ni] = g_next;
        parent[ni] = top.state;
        closed[ni] = 0;  // a reopening; cannot happen with a consistent heuristic
      } else {
        ni = kNoPush;
      }
      hc -= remove ? -1 : 1;
      if (ni != kNoPush) open.push({g_next + hval[ni], g_next, s});
      return true;
    });
  }
  if (goal < 0) throw std::logic_error("solve_optimal: the target is unreachable");

  // The chain of classes from the start to the goal; replaying it finds, in
  // each real state, a move into the next class, and its route.
  std::vector<int32_t> chain;
  for (int32_t s = goal; s >= 0; s = parent[static_cast<size_t>(s)]) chain.push_back(s);
  std::reverse(chain.begin(), chain.end());

  Plan& plan = result.plan;
  plan.tree = "optimal";
  plan.input = ws.input;
  plan.workspace = ws.grid;
  plan.row_offset = ws.row_offset;
  plan.col_offset = ws.col_offset;
  plan.lower_bound = sum_of_heights(input);
  plan.parent.resize(static_cast<size_t>(cells));
  for (int32_t c = 0; c < cells; ++c)
    plan.parent[static_cast<size_t>(c)] = ws.grid.col(c) == 0 ? kReservoir : c - 1;
  std::fill(heights.begin(), heights.end(), 0);
  for (size_t i = 1; i < chain.size(); ++i) {
    const uint64_t* wanted = table.key(chain[i]);
    world.search(heights.data());
    int32_t cell = -1;
    bool removal = false;
    for_each_move(world, heights.data(), tallest, [&](int32_t c, bool remove) {
      int32_t& hc = heights[static_cast<size_t>(c)];
      hc += remove ? -1 : 1;
      canonical.key(heights.data(), next.data());
      hc -= remove ? -1 : 1;
      if (!std::equal(next.begin(), next.end(), wanted)) return true;
      cell = c;
      removal = remove;
      return false;
    });
    if (cell < 0) throw std::logic_error("solve_optimal: the plan does not replay");
    const auto ci = static_cast<size_t>(cell);
    const std::vector<int32_t> route = world.route(
        heights.data(), cell, removal ? heights[ci] - 1 : heights[ci], removal ? -1 : +1);
    plan.add_routed(removal ? Op::Remove : Op::Add, cell, route);
    heights[ci] += removal ? -1 : 1;
  }

  result.status = ExactStatus::Optimal;
  result.operations = plan.operations();
  result.message = fmt::format("optimal: {} operations ({} states expanded)", result.operations,
                               result.expanded);
  return result;
}

}  // namespace termes::planner
