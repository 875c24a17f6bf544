// `termes bench quality`: how far the tree search gets below the paper's
// rmst, and how far everything is from the exact optimum on tiny instances.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>
#include <vector>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "termes/bench/PaperTables.hpp"
#include "termes/core/Progress.hpp"
#include "termes/core/RandomStructure.hpp"
#include "termes/planner/ExactSolver.hpp"
#include "termes/planner/LowerBounds.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/sim/PlanChecker.hpp"

namespace termes::bench {

namespace {

using planner::InnerLoop;
using planner::TreeKind;

struct Judge {
  const BenchOptions& options;
  std::ostream& out;
  int illegal = 0;

  int64_t ops(const Plan& plan) {
    if (options.check &&
        !sim::check_plan(plan, {.reachability = sim::PlanCheckOptions::Reachability::Never}).ok()) {
      fmt::print(out, "ILLEGAL {} plan\n", plan.tree);
      ++illegal;
    }
    return plan.operations();
  }
  int64_t rmst(const HeightMap& input) {
    return ops(
        planner::make_plan(input, {.tree = TreeKind::Rmst, .inner = {.mode = InnerLoop::Paper}}));
  }
  int64_t search(const HeightMap& input, double seconds, uint64_t seed = 1) {
    planner::PlannerOptions o{.tree = TreeKind::Search};
    o.search.time_limit_seconds = seconds;
    o.search.seed = seed;
    return ops(planner::make_plan(input, o));
  }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

}  // namespace

int run_quality(std::ostream& out, const BenchOptions& options) {
  Judge judge{options, out};
  const double T = options.search_seconds;
  // Progress in seconds of planned search: 45 + 2 x instances searches of T
  // seconds, about 30 s of exact solving and the 10 s scale search.
  const double planned = (45 + 2.0 * options.instances) * T + 30 + 10;
  double spent = 0;
  ProgressLine progress("bench quality");
  auto advance = [&](double seconds, const std::string& what) {
    progress.update(spent / planned, what);
    spent += seconds;
  };

  fmt::print(
      out,
      "1. Table 1 distribution (10x10, H15, 5 seeds per row), search {:.2f} s vs rmst (paper):\n\n",
      T);
  fmt::print(out, "| %Empty | RMST | search | search/RMST |\n|---:|---:|---:|---:|\n");
  std::vector<double> row_ratios;
  for (int p = 10; p <= 90; p += 10) {
    std::vector<double> r, s;
    for (int seed = 0; seed < 5; ++seed) {
      const HeightMap input =
          random_structure(10, 10, 15, p / 100.0, static_cast<uint64_t>(p * 1000 + seed));
      advance(T, fmt::format("table 1, {}% empty", p));
      r.push_back(static_cast<double>(judge.rmst(input)));
      s.push_back(static_cast<double>(judge.search(input, T)));
    }
    progress.done();
    row_ratios.push_back(median(s) / median(r));
    fmt::print(out, "| {} | {} | {} | {:.3f} |\n", p, median(r), median(s), row_ratios.back());
  }
  const double table1 = median(row_ratios);
  fmt::print(out, "\nmedian over rows of search/rmst: {:.4f} (target <= 0.75)\n\n", table1);

  fmt::print(out, "2. 15x15, H15, {} instances per row, search {:.2f} s; ratio search/rmst:\n\n",
             options.instances, T);
  fmt::print(out, "| %Empty | mean | std | published tree local search |\n|---:|---:|---:|---:|\n");
  for (const auto& [p, published] : {std::pair{30, 0.90}, std::pair{70, 0.87}}) {
    std::vector<double> ratios;
    for (int i = 0; i < options.instances; ++i) {
      const HeightMap input =
          random_structure(15, 15, 15, p / 100.0, static_cast<uint64_t>(700000 + p * 1000 + i));
      advance(T, fmt::format("15x15, {}% empty, instance {}", p, i + 1));
      ratios.push_back(static_cast<double>(judge.search(input, T)) /
                       static_cast<double>(judge.rmst(input)));
    }
    double mean = 0, var = 0;
    for (double x : ratios) mean += x;
    mean /= static_cast<double>(ratios.size());
    for (double x : ratios) var += (x - mean) * (x - mean);
    const double sd =
        ratios.size() > 1 ? std::sqrt(var / static_cast<double>(ratios.size() - 1)) : 0.0;
    progress.done();
    fmt::print(out, "| {} | {:.3f} | {:.3f} | {:.2f} |\n", p, mean, sd, published);
  }
  fmt::print(out, "(target: mean <= 0.85)\n\n");

  fmt::print(out, "3. Every 2x2 instance with heights 0..3 against the exact optimum (A*):\n\n");
  int instances = 0, solved = 0, search_optimal = 0, paper_optimal = 0, bound_tight = 0;
  int64_t worst_gap = 0;
  std::string worst;
  std::vector<HeightMap> gaps;
  for (int code = 0; code < 256; ++code) {
    HeightMap m(2, 2);
    for (int k = 0; k < 4; ++k) m.data()[k] = (code >> (2 * k)) & 3;
    advance(20.0 / 256, "2x2 instances against the optimum");
    ++instances;
    const planner::ExactResult exact = planner::solve_optimal(m);
    if (exact.status != planner::ExactStatus::Optimal) continue;
    ++solved;
    if (options.check && !sim::check_plan(exact.plan).ok()) ++judge.illegal;
    planner::PlannerOptions o{.tree = TreeKind::Search};
    o.search.iterations = 20000;  // deterministic
    const int64_t s = judge.ops(planner::make_plan(m, o));
    int64_t best_paper = INT64_MAX;
    for (TreeKind k : planner::all_tree_kinds())
      best_paper = std::min(best_paper, judge.ops(planner::make_plan(m, {.tree = k})));
    const int64_t bound = planner::lower_bounds(m).best();
    if (bound > exact.operations) {
      fmt::print(out, "BOUND ABOVE OPTIMUM on {} {} / {} {}\n", m(0, 0), m(0, 1), m(1, 0), m(1, 1));
      ++judge.illegal;
    }
    if (bound == exact.operations) ++bound_tight;
    if (s == exact.operations)
      ++search_optimal;
    else
      gaps.push_back(m);
    if (best_paper == exact.operations) ++paper_optimal;
    if (s - exact.operations > worst_gap) {
      worst_gap = s - exact.operations;
      worst = fmt::format("[[{},{}],[{},{}]]: optimum {}, search {}", m(0, 0), m(0, 1), m(1, 0),
                          m(1, 1), exact.operations, s);
    }
  }
  fmt::print(out,
             "instances {}, solved exactly {}; search optimal on {}, best paper tree (with "
             "offsets) optimal on {}; "
             "lower bound tight on {}\nlargest search gap: {} ({})\n\n",
             instances, solved, search_optimal, paper_optimal, bound_tight, worst_gap,
             worst.empty() ? "none" : worst);

  // Where the search missed the optimum, does a much longer search find a
  // tree that reaches it? If not, no tree found by any of our searches can.
  int rescued = 0;
  for (const HeightMap& m : gaps) {
    advance(10.0 / static_cast<double>(gaps.size()), "longer searches where search missed");
    const int64_t opt = planner::solve_optimal(m).operations;
    for (uint64_t seed = 1; seed <= 4; ++seed) {
      planner::PlannerOptions o{.tree = TreeKind::Search};
      o.search.iterations = 200000;
      o.search.seed = seed * 7717;
      if (judge.ops(planner::make_plan(m, o)) == opt) {
        ++rescued;
        break;
      }
    }
  }
  fmt::print(out,
             "of the {} instances where search missed the optimum, a 100x longer search "
             "(4 seeds x 2 threads x 200000 moves) reaches it on {}; on the other {} no tree "
             "we found does\n\n",
             gaps.size(), rescued, gaps.size() - static_cast<size_t>(rescued));

  progress.done();
  fmt::print(out, "4. Scale: 100x100, H15, 50% empty, search 10 s vs rmst:\n");
  {
    advance(10, "100x100 search");
    const HeightMap input = random_structure(100, 100, 15, 0.5, 4242);
    const int64_t r = judge.rmst(input);
    const auto t0 = std::chrono::steady_clock::now();
    const int64_t s = judge.search(input, 10.0);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    progress.done();
    fmt::print(out, "rmst {} -> search {} ({:.1f}% fewer) in {:.1f} s (target >= 15%)\n", r, s,
               100.0 * (1.0 - static_cast<double>(s) / static_cast<double>(r)), secs);
  }
  fmt::print(out, "illegal plans: {}\n", judge.illegal);
  return judge.illegal ? 1 : 0;
}

}  // namespace termes::bench
