#pragma once
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "termes/core/HeightMap.hpp"
#include "termes/planner/RootedTree.hpp"

namespace termes::planner {

/// The workspace is too small for the tree: some tower's ramp would need a
/// marker at S (Lemma 1 decays markers by one per step, and the path ran out).
struct NoRoomForRamps : std::logic_error {
  using std::logic_error::logic_error;
};

/// A child's marker list as its parent sees it: delayed by `shift` positions
/// (an even number, so add phases stay aligned with add phases).
struct ShiftedList {
  std::span<const int32_t> markers;
  int32_t shift = 0;

  int32_t length() const { return static_cast<int32_t>(markers.size()) + shift; }
  /// Marker i in the parent's frame: 0 during the delay.
  int32_t at(int32_t i) const { return i < shift ? 0 : markers[static_cast<size_t>(i - shift)]; }
};

/// Algorithm 3 of Kumar'14 for one node of height `height`, from its
/// children's (possibly shifted) lists; writes the node's list to `out`.
void construct_list(int32_t height, std::span<const ShiftedList> children,
                    std::vector<int32_t>& out);

/// Sum of |m[i] - m[i-1]|: the operations a list costs.
int64_t total_variation(std::span<const int32_t> markers);

/// Which inner loop builds the lists.
enum class InnerLoop {
  Paper,         ///< Algorithm 3 as printed: every child aligned with its parent
  PhaseOffsets,  ///< each child may be delayed by whole add/remove phase pairs
};

/// Options of the inner loop; defaults are defined here once.
struct InnerLoopOptions {
  InnerLoop mode = InnerLoop::PhaseOffsets;
  int32_t max_offset = 2;  ///< largest delay tried per child, in add/remove pairs
  /// Return the paper's lists when the node-by-node offsets do not beat them.
  bool paper_fallback = true;
};

/// Chooses, at a node, the delay of each child (0..max_offset pairs) that
/// minimises the node's own total variation; ties prefer smaller delays.
/// Writes the list to `out`, sets each `children[i].shift` to the chosen
/// delay (in positions), and returns the list's total variation. Nodes with
/// more than three children (only S) keep every child aligned.
int64_t best_shifted_list(int32_t height, std::span<ShiftedList> children, int32_t max_offset,
                          std::vector<int32_t>& out);

/// The marker list of every node of a rooted tree (Kumar'14, Algorithms 2-3):
/// the successive heights each tower passes through, alternating
/// non-decreasing (add) and non-increasing (remove) intervals, in the node's
/// own frame, plus the delay its parent applies to it.
class MarkerLists {
 public:
  std::span<const int32_t> of(int32_t node) const {
    return {pool_.data() + offset_[node], static_cast<size_t>(length_[node])};
  }
  int32_t length(int32_t node) const { return length_[node]; }
  /// Positions by which the parent delays this node's list (even; 0 for the paper).
  int32_t shift(int32_t node) const { return shift_[node]; }
  /// True if some node in the subtree of `node` changes height in the node's
  /// own interval k (1-based; requires length(node) > k). Lets plan
  /// generation skip subtrees with nothing to do in a phase.
  bool active(int32_t node, int32_t k) const {
    return active_[static_cast<size_t>(offset_[node] + k)] != 0;
  }
  /// Sum over nodes of the total variation of their lists; equal to the
  /// number of operations of the plan Algorithm 4 generates.
  int64_t total_variation() const;

 private:
  friend MarkerLists build_marker_lists(const RootedTree& tree, const HeightMap& target,
                                        const InnerLoopOptions& options);
  void compute_activity(const RootedTree& tree);
  std::vector<int64_t> offset_;
  std::vector<int32_t> length_;
  std::vector<int32_t> shift_;
  std::vector<int32_t> pool_;
  std::vector<uint8_t> active_;  // parallel to pool_: entry k for interval k
};

/// Algorithms 2 and 3 of Kumar'14, bottom-up over `tree`, optionally with
/// phase offsets. `target` holds the workspace heights (row-major, one per
/// cell); S has height 0. With InnerLoop::PhaseOffsets the result is never
/// worse than the paper's: if the offsets chosen node by node do not lower
/// the total, the paper's lists are returned.
///
/// Why delayed lists stay legal: Theorem 1 uses only that every list starts
/// at 0, alternates non-decreasing and non-increasing intervals and ends at
/// the node's height, and that Algorithm 3 gives L_P(k) <= L_C(k) for odd k
/// and L_P(k) >= L_C(k) - 1 for even k for every child C with a k-th marker
/// (Lemmas 2-5 follow from these alone). A child list delayed by 2d zeros is
/// again such a list (zero-length intervals are both non-decreasing and
/// non-increasing), and Algorithm 3 applied to the delayed lists establishes
/// both relations against them; prepending the same zeros to a parent and
/// all its children keeps the relations, so in one global frame every node's
/// list is its own list delayed by the sum of the delays on its path, and the
/// proof of Theorem 1 applies verbatim. Delays only add zeros, so Lemma 1
/// still keeps S's list at 0. Throws NoRoomForRamps if S would need a
/// non-zero marker, i.e. the workspace is too small for the tree.
MarkerLists build_marker_lists(const RootedTree& tree, const HeightMap& target,
                               const InnerLoopOptions& options = {});

}  // namespace termes::planner
