#include "termes/planner/RootedTree.hpp"

#include <stdexcept>

namespace termes::planner {

RootedTree::RootedTree(std::vector<int32_t> parent) : parent_(std::move(parent)) {
  const int32_t n = cells();
  child_begin_.assign(static_cast<size_t>(n) + 2, 0);
  for (int32_t c = 0; c < n; ++c) {
    const int32_t p = parent_[c];
    if (p < kReservoir || p >= n || p == c)
      throw std::invalid_argument("parent array: entry out of range");
    ++child_begin_[(p == kReservoir ? n : p) + 1];
  }
  for (int32_t v = 0; v <= n; ++v) child_begin_[v + 1] += child_begin_[v];
  child_.resize(static_cast<size_t>(n));
  std::vector<int32_t> fill(child_begin_.begin(), child_begin_.end() - 1);
  for (int32_t c = 0; c < n; ++c) child_[fill[parent_node(c)]++] = c;
  order_.reserve(static_cast<size_t>(n) + 1);
  order_.push_back(root());
  for (size_t i = 0; i < order_.size(); ++i)
    for (int32_t ch : children(order_[i])) order_.push_back(ch);
  if (static_cast<int32_t>(order_.size()) != n + 1)
    throw std::invalid_argument("parent array: some cells do not reach the reservoir (a cycle)");
}

}  // namespace termes::planner
