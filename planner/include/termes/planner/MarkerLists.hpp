#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "termes/core/HeightMap.hpp"
#include "termes/planner/RootedTree.hpp"

namespace termes::planner {

/// The marker list of every node of a rooted tree (Kumar'14, Algorithms 2-3):
/// the successive heights each tower passes through, alternating
/// non-decreasing (add) and non-increasing (remove) intervals.
class MarkerLists {
 public:
  std::span<const int32_t> of(int32_t node) const {
    return {pool_.data() + offset_[node], static_cast<size_t>(length_[node])};
  }
  int32_t length(int32_t node) const { return length_[node]; }
  /// True if some node in the subtree of `node` changes height in interval
  /// k (1-based; requires length(node) > k). Lets plan generation skip
  /// subtrees with nothing to do in a phase.
  bool active(int32_t node, int32_t k) const {
    return active_[static_cast<size_t>(offset_[node] + k)] != 0;
  }
  /// Sum over nodes of the total variation of their lists; equal to the
  /// number of operations of the plan Algorithm 4 generates.
  int64_t total_variation() const;

 private:
  friend MarkerLists build_marker_lists(const RootedTree& tree, const HeightMap& target);
  std::vector<int64_t> offset_;
  std::vector<int32_t> length_;
  std::vector<int32_t> pool_;
  std::vector<uint8_t> active_;  // parallel to pool_: entry k for interval k
};

/// Algorithms 2 and 3 of Kumar'14, bottom-up over `tree`. `target` holds the
/// workspace heights (row-major, one per cell); S has height 0. Throws
/// std::logic_error if S would need a non-zero marker, i.e. the workspace is
/// too small for the tree (impossible after compute_workspace()).
MarkerLists build_marker_lists(const RootedTree& tree, const HeightMap& target);

}  // namespace termes::planner
