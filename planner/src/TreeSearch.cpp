#include "termes/planner/TreeSearch.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <thread>

#include "termes/planner/IncrementalTree.hpp"
#include "termes/planner/Planner.hpp"

namespace termes::planner {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::array kSeedTrees = {TreeKind::Rmst, TreeKind::Mst,     TreeKind::Rbr,
                                   TreeKind::Cbc,  TreeKind::RbrLast, TreeKind::CbcLast};

struct ThreadResult {
  std::vector<int32_t> parent;
  int64_t cost = 0;
  int64_t seed_cost = 0;
  int64_t iterations = 0;
};

ThreadResult run_thread(const Workspace& ws, const SearchOptions& options,
                        const InnerLoopOptions& inner, int32_t index, Clock::time_point deadline) {
  SplitMix64 rng(options.seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(index) + 1);
  const TreeKind seed_kind = kSeedTrees[static_cast<size_t>(index) % kSeedTrees.size()];
  ThreadResult best;
  best.parent = build_tree(ws, seed_kind);
  IncrementalTree tree(ws.grid, ws.target, best.parent, inner);
  // Moves far from any block rarely change the cost: focus where lists move.
  const std::vector<int32_t> focus = options.focus ? tree.busy_cells() : std::vector<int32_t>{};
  tree.focus_on(focus);
  best.cost = best.seed_cost = tree.cost();
  int64_t current = tree.cost();
  int32_t stall = 0, kicks = 0;
  const auto start = Clock::now();
  double temperature = options.start_temperature;
  for (int64_t it = 0;; ++it) {
    if (options.iterations > 0 && it >= options.iterations) {
      best.iterations = it;
      break;
    }
    if ((it & 63) == 0) {
      const auto now = Clock::now();
      if (options.iterations == 0 && now >= deadline) {
        best.iterations = it;
        break;
      }
      // Anneal linearly to zero over the budget (iterations if given, so the
      // result stays deterministic; else wall time).
      const double progress =
          options.iterations > 0
              ? static_cast<double>(it) / static_cast<double>(options.iterations)
              : std::chrono::duration<double>(now - start).count() / options.time_limit_seconds;
      temperature = options.start_temperature * std::max(0.0, 1.0 - progress);
    }
    if (!tree.random_move(rng)) continue;
    const int64_t delta = tree.cost() - current;
    const bool accept =
        delta <= 0 || (temperature > 0 && static_cast<double>(rng.next() >> 11) * 0x1.0p-53 <
                                              std::exp(-static_cast<double>(delta) / temperature));
    if (accept) {
      tree.commit();
      current = tree.cost();
      if (current < best.cost) {
        best.cost = current;
        best.parent = tree.parent_array();
        stall = 0;
        kicks = 0;
        continue;
      }
    } else {
      tree.undo();
    }
    if (++stall < options.kick_after) continue;
    stall = 0;
    if (++kicks >= options.restart_after_kicks) {
      kicks = 0;
      tree = IncrementalTree(ws.grid, ws.target, best.parent, inner);
      tree.focus_on(focus);
    }
    for (int32_t k = 0; k < options.kick_moves; ++k)
      if (tree.random_move(rng)) tree.commit();
    current = tree.cost();
  }
  return best;
}

}  // namespace

SearchResult search_tree(const Workspace& ws, const SearchOptions& options,
                         const InnerLoopOptions& inner) {
  const int32_t threads =
      options.threads > 0 ? options.threads
                          : std::max(1, static_cast<int32_t>(std::thread::hardware_concurrency()));
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(options.time_limit_seconds));
  std::vector<ThreadResult> results(static_cast<size_t>(threads));
  std::vector<std::thread> workers;
  for (int32_t t = 1; t < threads; ++t)
    workers.emplace_back(
        [&, t] { results[static_cast<size_t>(t)] = run_thread(ws, options, inner, t, deadline); });
  results[0] = run_thread(ws, options, inner, 0, deadline);
  for (auto& w : workers) w.join();

  SearchResult out;
  out.threads = threads;
  size_t winner = 0;
  out.seed_cost = results[0].seed_cost;
  for (size_t t = 0; t < results.size(); ++t) {
    out.iterations += results[t].iterations;
    out.seed_cost = std::min(out.seed_cost, results[t].seed_cost);
    if (results[t].cost < results[winner].cost) winner = t;
  }
  out.parent = std::move(results[winner].parent);
  out.cost = results[winner].cost;
  out.status = out.cost < out.seed_cost ? SearchStatus::Improved : SearchStatus::NoImprovement;
  return out;
}

}  // namespace termes::planner
