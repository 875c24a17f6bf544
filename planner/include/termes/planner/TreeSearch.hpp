#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "termes/planner/MarkerLists.hpp"
#include "termes/planner/Workspace.hpp"

namespace termes::planner {

/// Options of the tree local search; defaults are defined here once and the
/// command line prints them from here.
struct SearchOptions {
  double time_limit_seconds = 1.0;  ///< wall-clock budget, used when iterations == 0
  int64_t iterations =
      0;  ///< moves per thread; > 0 (with fixed threads) makes the result deterministic
  uint64_t seed = 1;
  int32_t threads = 0;              ///< 0 = one per hardware thread
  int32_t kick_after = 800;         ///< non-improving moves before a kick
  int32_t kick_moves = 4;           ///< random moves a kick applies unconditionally
  int32_t restart_after_kicks = 4;  ///< kicks before restarting from the best tree
  bool focus = true;                ///< draw moves near cells whose seed lists are non-zero
  /// Annealing: accept a move costing d more with probability exp(-d/T), T
  /// falling linearly to 0. Hot enough to climb over several operations
  /// early; the restarts keep the walk near the best tree. Chosen together
  /// with the kick sizes on Table 1 at 150,000 moves per thread, seeds 1-9:
  /// T0 = 0.5 with kicks of 6 after 400 gave a median row ratio of 0.737 to
  /// 0.757 (0.749 on average), this 0.739 on 8 seeds and 0.750 on one. The
  /// mean ratio over instances is unchanged (0.734): the gain is on the 60%
  /// row's median instances, which the cold search left at 913-921.
  double start_temperature = 8.0;
};

/// How a search ended (a status value, not an exception).
enum class SearchStatus { Improved, NoImprovement };

struct SearchResult {
  SearchStatus status = SearchStatus::NoImprovement;
  std::vector<int32_t> parent;  ///< the best tree found (kReservoir = S)
  int64_t cost = 0;             ///< its cost under the phase-offset inner loop
  int64_t seed_cost = 0;        ///< the best seed tree's cost
  int64_t iterations = 0;       ///< moves tried, over all threads
  int32_t threads = 0;
};

/// Anytime local search over spanning trees of G (Kumar'14, Future Work).
/// Each thread starts from a paper tree (rmst, mst, rbr, ... in turn),
/// applies random edge exchanges evaluated incrementally (IncrementalTree),
/// accepts moves that do not raise the cost (and, while annealing, some that
/// do), and escapes local optima with kicks of random moves and restarts
/// from its best tree. Threads are
/// independent and the best result wins, lowest thread on ties, so a fixed
/// seed, iteration budget and thread count give the same tree every time
/// (the thread count picks the seed trees, so fix it across machines).
SearchResult search_tree(const Workspace& ws, const SearchOptions& options,
                         const InnerLoopOptions& inner);

}  // namespace termes::planner
