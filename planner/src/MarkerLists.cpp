#include "termes/planner/MarkerLists.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace termes::planner {

int64_t total_variation(std::span<const int32_t> markers) {
  int64_t total = 0;
  for (size_t i = 1; i < markers.size(); ++i) total += std::abs(markers[i] - markers[i - 1]);
  return total;
}

int64_t MarkerLists::total_variation() const {
  int64_t total = 0;
  for (size_t v = 0; v < length_.size(); ++v)
    total += planner::total_variation(of(static_cast<int32_t>(v)));
  return total;
}

void construct_list(int32_t h, std::span<const ShiftedList> kids, std::vector<int32_t>& list) {
  list.assign(1, 0);  // Algorithm 2, step 1
  if (kids.empty()) {
    list.push_back(h);  // Algorithm 3, step 1
    return;
  }
  int32_t len = 0;
  for (const ShiftedList& k : kids) len = std::max(len, k.length());
  for (int32_t i = 1; i < len; ++i) {  // step 4, with 0-based i = paper's i - 1
    const bool even = (i + 1) % 2 == 0;
    int32_t g = even ? std::numeric_limits<int32_t>::min() : std::numeric_limits<int32_t>::max();
    for (const ShiftedList& k : kids) {
      if (k.length() <= i) continue;
      const int32_t v = k.at(i);
      g = even ? std::max(g, v - 1) : std::min(g, v);
    }
    list.push_back(even ? std::max(list.back(), g) : std::min(list.back(), g));
  }
  // Step 5: make the user-specified height the last marker.
  if (len % 2 == 0) {
    if (list.back() <= h)
      list.back() = h;
    else
      list.push_back(h);
  } else {
    if (list.back() >= h)
      list.back() = h;
    else
      list.push_back(h);
  }
}

int64_t best_shifted_list(int32_t h, std::span<ShiftedList> kids, int32_t max_offset,
                          std::vector<int32_t>& out) {
  for (ShiftedList& k : kids) k.shift = 0;
  construct_list(h, kids, out);
  int64_t best_tv = total_variation(out);
  // Delaying a child whose list is all zeros only lengthens it: keep those
  // aligned, and enumerate delays for the others.
  size_t movable[3];
  size_t n = 0;
  for (size_t i = 0; i < kids.size(); ++i) {
    const auto& m = kids[i].markers;
    if (std::any_of(m.begin(), m.end(), [](int32_t v) { return v != 0; })) {
      if (n == 3) return best_tv;  // only S has more than three children
      movable[n++] = i;
    }
  }
  if (n == 0 || max_offset <= 0) return best_tv;
  size_t best_len = out.size();
  std::vector<int32_t> trial;
  int32_t offsets[3] = {0, 0, 0}, best[3] = {0, 0, 0};
  // Odometer over {0..max_offset}^n, all-zero first so ties keep the paper's lists.
  while (true) {
    size_t d = 0;
    while (d < n && offsets[d] == max_offset) offsets[d++] = 0;
    if (d == n) break;
    ++offsets[d];
    for (size_t i = 0; i < n; ++i) kids[movable[i]].shift = 2 * offsets[i];
    construct_list(h, kids, trial);
    const int64_t tv = total_variation(trial);
    if (tv < best_tv || (tv == best_tv && trial.size() < best_len)) {
      best_tv = tv;
      best_len = trial.size();
      std::copy(offsets, offsets + n, best);
      out.swap(trial);
    }
  }
  for (size_t i = 0; i < n; ++i) kids[movable[i]].shift = 2 * best[i];
  return best_tv;
}

void MarkerLists::compute_activity(const RootedTree& tree) {
  active_.assign(pool_.size(), 0);
  const auto& order = tree.bfs_order();
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const int32_t node = *it;
    const auto list = of(node);
    for (int32_t k = 1; k < length_[node]; ++k) {
      bool any = list[static_cast<size_t>(k)] != list[static_cast<size_t>(k - 1)];
      for (int32_t c : tree.children(node)) {
        if (any) break;
        const int32_t kc = k - shift_[c];  // the child's own interval
        any = kc >= 1 && kc < length_[c] && active(c, kc);
      }
      active_[static_cast<size_t>(offset_[node] + k)] = any ? 1 : 0;
    }
  }
}

MarkerLists build_marker_lists(const RootedTree& tree, const HeightMap& target,
                               const InnerLoopOptions& options) {
  const int32_t nodes = tree.nodes();
  auto build = [&](bool offsets) {
    MarkerLists m;
    m.offset_.assign(static_cast<size_t>(nodes), 0);
    m.length_.assign(static_cast<size_t>(nodes), 0);
    m.shift_.assign(static_cast<size_t>(nodes), 0);
    m.pool_.reserve(static_cast<size_t>(nodes) * 3);
    std::vector<int32_t> list;
    std::vector<ShiftedList> kids;
    const auto& order = tree.bfs_order();
    for (auto it = order.rbegin(); it != order.rend(); ++it) {  // children before parents
      const int32_t node = *it;
      const int32_t h = node == tree.root() ? 0 : target.data()[node];
      const auto children = tree.children(node);
      kids.clear();
      for (int32_t c : children) kids.push_back({m.of(c), 0});
      if (offsets && node != tree.root()) {
        best_shifted_list(h, kids, options.max_offset, list);
        for (size_t i = 0; i < children.size(); ++i) m.shift_[children[i]] = kids[i].shift;
      } else {
        construct_list(h, kids, list);
      }
      m.offset_[node] = static_cast<int64_t>(m.pool_.size());
      m.length_[node] = static_cast<int32_t>(list.size());
      m.pool_.insert(m.pool_.end(), list.begin(), list.end());
    }
    return m;
  };
  MarkerLists m = build(false);
  if (options.mode == InnerLoop::PhaseOffsets) {
    MarkerLists shifted = build(true);
    if (!options.paper_fallback || shifted.total_variation() < m.total_variation())
      m = std::move(shifted);
  }
  for (int32_t v : m.of(tree.root()))
    if (v != 0)
      throw NoRoomForRamps(
          "marker lists: the reservoir needs a non-zero marker; workspace too small");
  m.compute_activity(tree);
  return m;
}

}  // namespace termes::planner
