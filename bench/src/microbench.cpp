// Google Benchmark micro-benchmarks of the planner's hot paths.
#include <benchmark/benchmark.h>

#include "termes/core/RandomStructure.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/sim/PlanChecker.hpp"

namespace {

using termes::planner::TreeKind;

void BM_Plan(benchmark::State& state, TreeKind kind) {
  const auto side = static_cast<int32_t>(state.range(0));
  const termes::HeightMap input = termes::random_structure(side, side, 15, 0.5, 42);
  int64_t ops = 0;
  for (auto _ : state) {
    const termes::Plan plan = termes::planner::make_plan(input, {.tree = kind});
    ops = plan.operations();
    benchmark::DoNotOptimize(ops);
  }
  state.counters["operations"] = static_cast<double>(ops);
}

void BM_Check(benchmark::State& state) {
  const auto side = static_cast<int32_t>(state.range(0));
  const termes::Plan plan =
      termes::planner::make_plan(termes::random_structure(side, side, 15, 0.5, 42));
  for (auto _ : state) benchmark::DoNotOptimize(termes::sim::check_plan(plan).ok());
}

BENCHMARK_CAPTURE(BM_Plan, rmst, TreeKind::Rmst)
    ->Arg(10)
    ->Arg(50)
    ->Arg(200)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, mst, TreeKind::Mst)->Arg(10)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, rbr, TreeKind::Rbr)->Arg(10)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Check)->Arg(10)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
