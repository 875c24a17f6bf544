#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "termes/core/HeightMap.hpp"

namespace termes::planner {

/// A spanning tree of G rooted at the reservoir S, with children lists and a
/// breadth-first order. Node ids are cell indices 0..n-1 and S = n.
class RootedTree {
 public:
  /// Builds from a parent array (kReservoir = S). Throws std::invalid_argument
  /// if the array has a cycle or an out-of-range entry.
  explicit RootedTree(std::vector<int32_t> parent);

  int32_t cells() const { return static_cast<int32_t>(parent_.size()); }
  int32_t root() const { return cells(); }
  int32_t nodes() const { return cells() + 1; }
  /// Parent node id (S = root()); undefined for the root.
  int32_t parent_node(int32_t node) const {
    return parent_[node] == kReservoir ? root() : parent_[node];
  }
  const std::vector<int32_t>& parent() const { return parent_; }
  /// Children of a node, in ascending cell order.
  std::span<const int32_t> children(int32_t node) const {
    return {child_.data() + child_begin_[node],
            static_cast<size_t>(child_begin_[node + 1] - child_begin_[node])};
  }
  /// Every node, parents before children, starting with S.
  const std::vector<int32_t>& bfs_order() const { return order_; }

 private:
  std::vector<int32_t> parent_;
  std::vector<int32_t> child_begin_;
  std::vector<int32_t> child_;
  std::vector<int32_t> order_;
};

}  // namespace termes::planner
