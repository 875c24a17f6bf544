#pragma once
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "termes/core/HeightMap.hpp"
#include "termes/core/RandomStructure.hpp"
#include "termes/planner/MarkerLists.hpp"

namespace termes::planner {

/// A spanning tree of G whose marker-list cost is kept up to date under
/// edge exchanges, for local search. A move adds a non-tree edge (u, v) and
/// removes an edge of the cycle it closes, re-hanging a subtree; only the
/// lists on the re-hung path and on the paths from the old and new
/// attachment points to S can change, so only those are recomputed.
class IncrementalTree {
 public:
  /// `parent` uses kReservoir for S.
  IncrementalTree(const Grid& grid, const HeightMap& target, std::vector<int32_t> parent,
                  InnerLoopOptions inner);

  /// Total operations of the current tree (sum of list total variations).
  int64_t cost() const { return cost_; }
  /// The current parent array (kReservoir = S).
  std::vector<int32_t> parent_array() const;

  /// Applies a random edge exchange. Returns false (and changes nothing) if
  /// the drawn edge was already in the tree.
  bool random_move(SplitMix64& rng);
  /// Draws the moved edge's first end only from `cells` (all cells if empty).
  void focus_on(std::vector<int32_t> cells) { focus_ = std::move(cells); }
  /// Cells whose current list has a marker above 0, and their neighbours:
  /// where moves can change the cost.
  std::vector<int32_t> busy_cells() const;
  /// Undoes the last successful random_move().
  void undo();
  /// Forgets the undo log (the last move is kept).
  void commit() { log_.clear(); }

  /// The cost recomputed from scratch, for tests of the incremental update.
  int64_t full_cost() const;

 private:
  static constexpr int32_t kNoChild = -1;
  struct Saved {
    int32_t node;
    std::vector<int32_t> list;
    std::array<std::pair<int32_t, int32_t>, 4> child_shift;  // (child, old shift); child -1 = none
  };
  struct Reparent {
    int32_t node;
    int32_t old_parent;
  };

  int32_t root() const { return grid_.cells(); }
  void set_parent(int32_t node, int32_t p);
  /// Recomputes a node's list; returns whether the list changed.
  bool recompute(int32_t node);
  void recompute_paths(const std::vector<int32_t>& bottom_up, int32_t start_a, int32_t start_b);

  Grid grid_;
  const HeightMap* target_;
  InnerLoopOptions inner_;
  std::vector<int32_t> parent_;                   // node ids; S = root()
  std::vector<std::array<int32_t, 4>> children_;  // sorted, kNoChild-padded; none kept for S
  std::vector<std::vector<int32_t>> lists_;
  std::vector<int32_t> shift_;
  int64_t cost_ = 0;
  int64_t saved_cost_ = 0;
  std::vector<Saved> log_;
  std::vector<Reparent> reparents_;
  std::vector<int32_t> mark_;  // scratch: generation stamps for path marking
  int32_t stamp_ = 0;
  std::vector<int32_t> dirty_;  // move stamp of nodes whose list changed in this move
  int32_t move_ = 0;
  std::vector<ShiftedList> kids_;
  std::vector<int32_t> focus_;
  std::vector<int32_t> scratch_;
};

}  // namespace termes::planner
