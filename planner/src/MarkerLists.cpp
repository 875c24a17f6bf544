#include "termes/planner/MarkerLists.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace termes::planner {

int64_t MarkerLists::total_variation() const {
  int64_t total = 0;
  for (size_t v = 0; v < length_.size(); ++v) {
    const auto list = of(static_cast<int32_t>(v));
    for (size_t i = 1; i < list.size(); ++i) total += std::abs(list[i] - list[i - 1]);
  }
  return total;
}

MarkerLists build_marker_lists(const RootedTree& tree, const HeightMap& target) {
  const int32_t nodes = tree.nodes();
  MarkerLists m;
  m.offset_.assign(static_cast<size_t>(nodes), 0);
  m.length_.assign(static_cast<size_t>(nodes), 0);
  m.pool_.reserve(static_cast<size_t>(nodes) * 3);
  m.active_.reserve(static_cast<size_t>(nodes) * 3);
  std::vector<int32_t> list;
  const auto& order = tree.bfs_order();
  for (auto it = order.rbegin(); it != order.rend(); ++it) {  // children before parents
    const int32_t node = *it;
    const int32_t h = node == tree.root() ? 0 : target.data()[node];
    const auto kids = tree.children(node);
    list.assign(1, 0);  // Algorithm 2, step 1
    if (kids.empty()) {
      list.push_back(h);  // Algorithm 3, step 1
    } else {
      int32_t len = 0;
      for (int32_t k : kids) len = std::max(len, m.length_[k]);
      for (int32_t i = 1; i < len; ++i) {  // step 4, with 0-based i = paper's i - 1
        const bool even = (i + 1) % 2 == 0;
        int32_t g =
            even ? std::numeric_limits<int32_t>::min() : std::numeric_limits<int32_t>::max();
        for (int32_t k : kids) {
          if (m.length_[k] <= i) continue;
          const int32_t v = m.pool_[static_cast<size_t>(m.offset_[k] + i)];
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
    m.offset_[node] = static_cast<int64_t>(m.pool_.size());
    m.length_[node] = static_cast<int32_t>(list.size());
    m.pool_.insert(m.pool_.end(), list.begin(), list.end());
    // Activity of interval k: this node moves, or some child's subtree does.
    m.active_.push_back(0);
    for (size_t k = 1; k < list.size(); ++k) {
      bool any = list[k] != list[k - 1];
      for (size_t c = 0; !any && c < kids.size(); ++c)
        any = m.length_[kids[c]] > static_cast<int32_t>(k) &&
              m.active(kids[c], static_cast<int32_t>(k));
      m.active_.push_back(any ? 1 : 0);
    }
  }
  for (int32_t v : m.of(tree.root()))
    if (v != 0)
      throw std::logic_error(
          "marker lists: the reservoir needs a non-zero marker; workspace too small");
  return m;
}

}  // namespace termes::planner
