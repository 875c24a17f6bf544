// `termes bench robots`: the multi-robot targets. Teams of 1 to 32 robots
// on the Table 2 models and Table 1 random instances; every schedule is
// judged by the independent schedule checker.
#include <algorithm>
#include <array>
#include <filesystem>
#include <ostream>
#include <vector>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "termes/bench/PaperTables.hpp"
#include "termes/core/Progress.hpp"
#include "termes/core/RandomStructure.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/render/Chart.hpp"
#include "termes/render/Svg.hpp"
#include "termes/sim/MakespanObjective.hpp"
#include "termes/sim/PlanChecker.hpp"
#include "termes/sim/ScheduleChecker.hpp"
#include "termes/sim/Simulator.hpp"

namespace termes::bench {

namespace {

constexpr std::array<int32_t, 7> kTeams = {1, 2, 3, 4, 8, 16, 32};
// Team sizes at which the tree is chosen for the team.
constexpr std::array<int32_t, 5> kTreeTeams = {1, 2, 3, 4, 8};
// The team table's tree searches run on a move budget, not a time limit:
// trees found in a second differed from run to run and from K to K (Eiffel
// with 8 robots chose trees of 1631 and 1792 ticks in two runs), so the
// team speed-up compared different trees. 150,000 moves per thread find
// the same block counts as a second did (Eiffel 269, Empire State 362) in
// about 0.4 s.
constexpr int64_t kTeamSearchMoves = 150000;
constexpr int32_t kTeamSearchThreads = 2;

struct Instance {
  std::string name;
  HeightMap input;
  bool table2;
};

std::vector<Instance> instances(const BenchOptions& options) {
  std::vector<Instance> v;
  for (const char* f :
       {"eiffel.txt", "empire_state.txt", "taj_mahal.txt", "giza.txt", "disney_hall.txt"}) {
    v.push_back({std::filesystem::path(f).stem().string(),
                 read_structure((std::filesystem::path(options.data_dir) / f).string()), true});
  }
  // Table 1's recipe and seeds (10x10, heights 1..15, p% empty, seed p*1000).
  for (int p : {30, 60, 90})
    v.push_back({fmt::format("random10x10-{}%", p),
                 random_structure(10, 10, 15, p / 100.0, static_cast<uint64_t>(p) * 1000), false});
  return v;
}

struct Run {
  sim::SimResult result;
  bool legal = true;
};

Run run(const Plan& plan, sim::SimOptions opts, const BenchOptions& options) {
  Run r{sim::simulate(plan, opts)};
  if (options.check) r.legal = sim::check_schedule(r.result.schedule).ok();
  return r;
}

}  // namespace

int run_robots(std::ostream& out, const BenchOptions& options) {
  int illegal = 0;
  int speedup3_ok = 0, speedup8_ok = 0, ratio_ok = 0, ratio_cells = 0, table2_models = 0;
  bool honest = true;
  double disney_median_ms = -1, disney_mean_ms = -1, disney_all_median_ms = -1;

  fmt::print(out,
             "Robots: the rmst plan (phase offsets) executed by K robots, each schedule the "
             "shortest of four coordinator policies: task order urgency or layers, with 4 "
             "candidate tasks per free robot or 1 (column order). speed-up = "
             "makespan(1)/makespan(K); LB = max(longest chain of actions on one cell, "
             "ceil(sum of shortest conceivable trips / K)); uncongested = the same DAG "
             "list-scheduled with every trip at its shortest and no robot ever waiting for "
             "another (not a bound: a yardstick); ms/tick = coordinator time per "
             "tick, mean over all ticks, and median over ticks that planned a trip.\n\n");
  fmt::print(out,
             "| Instance | ops | plan ticks | K | makespan | LB | makespan/LB | uncongested | "
             "makespan/uncongested | speed-up | efficiency | order | ms/tick mean | ms/planning "
             "tick median | legal |\n");
  fmt::print(out, "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---|\n");
  // The progress line counts simulations: every team on every instance, the
  // tree choices and the task sizes.
  const std::vector<Instance> all = instances(options);
  const double total = static_cast<double>(all.size() * kTeams.size() + 5 * kTreeTeams.size() + 10);
  double done = 0;
  ProgressLine progress("bench robots");
  render::LineChart makespans{.title = "Makespan against team size",
                              .x_label = "robots K",
                              .y_label = "makespan (ticks)",
                              .log2_x = true};
  render::LineChart speedups{.title = "Speed-up against team size",
                             .x_label = "robots K",
                             .y_label = "makespan(1) / makespan(K)",
                             .log2_x = true};
  for (const Instance& inst : all) {
    const Plan plan = planner::make_plan(inst.input);
    if (options.check && !sim::check_plan(plan).ok()) ++illegal;
    int64_t solo = 0;
    if (inst.table2) ++table2_models;
    const int colour = static_cast<int>(makespans.series.size() / 2);
    render::ChartSeries made{.name = inst.name, .colour = colour};
    render::ChartSeries bound{.name = "lower bound LB (dashed)", .dashed = true, .colour = colour};
    render::ChartSeries gain{.name = inst.name, .colour = colour};
    for (int32_t k : kTeams) {
      progress.update(done / total, fmt::format("{} with {} robots", inst.name, k));
      const Run r = run(plan, {.robots = k}, options);
      ++done;
      progress.done();
      const auto& res = r.result;
      illegal += r.legal ? 0 : 1;
      const int64_t m = res.schedule.makespan;
      if (k == 1) {
        solo = m;
        honest &= m <= res.plan_ticks * 105 / 100;
      }
      const double speedup = static_cast<double>(solo) / static_cast<double>(m);
      const double ratio = static_cast<double>(m) / static_cast<double>(res.lower_bound);
      made.points.emplace_back(k, static_cast<double>(m));
      bound.points.emplace_back(k, static_cast<double>(res.lower_bound));
      gain.points.emplace_back(k, speedup);
      if (inst.table2) {
        if (k == 3 && speedup >= 2.5) ++speedup3_ok;
        if (k == 8 && speedup >= 5.0) ++speedup8_ok;
        if (k <= 8) {
          ++ratio_cells;
          ratio_ok += ratio <= 1.3 ? 1 : 0;
        }
      }
      if (inst.name == "disney_hall" && k == 32) {
        disney_median_ms = res.median_planning_tick_seconds * 1e3;
        disney_mean_ms = res.mean_tick_seconds * 1e3;
        disney_all_median_ms = res.median_tick_seconds * 1e3;
      }
      fmt::print(
          out,
          "| {} | {} | {} | {} | {} | {} | {:.2f} | {} | {:.2f} | {:.2f} | {:.2f} | {} | "
          "{:.3f} | {:.3f} | {} |\n",
          inst.name, plan.operations(), res.plan_ticks, k, m, res.lower_bound, ratio,
          res.uncongested,
          static_cast<double>(m) / static_cast<double>(std::max<int64_t>(res.uncongested, 1)),
          speedup, speedup / k,
          fmt::format("{} {}", res.order == sim::TaskOrder::Layers ? "layers" : "urgency",
                      res.candidates),
          res.mean_tick_seconds * 1e3, res.median_planning_tick_seconds * 1e3,
          options.check ? (r.legal ? "yes" : "NO") : "unchecked");
    }
    makespans.series.push_back(std::move(made));
    makespans.series.push_back(std::move(bound));
    speedups.series.push_back(std::move(gain));
  }
  {
    render::ChartSeries ideal{.name = "ideal: speed-up K", .dashed = true, .colour = 8};
    for (int32_t k : kTeams) ideal.points.emplace_back(k, k);
    speedups.series.push_back(std::move(ideal));
  }
  if (!options.plot.empty()) {
    render::write_picture(
        render::line_charts_svg("termes bench robots: the rmst plan executed by K robots",
                                {makespans, speedups}),
        options.plot);
    fmt::print(out, "plot: {}\n", options.plot);
  }

  fmt::print(out,
             "\nTree choice for the team (--objective makespan) at K = 1, 2, 3, 4 and 8: every "
             "strategy but tbt, simulated; rmst's single trunk against the fastest tree. "
             "team speed-up = best makespan with 1 robot / best makespan with K, each over "
             "the same trees (three searched trees, seeds 1 to 3, {} moves per thread on {} "
             "threads each, so the same trees for every K, in every run and on every machine). "
             "LB is the chosen plan's own bound, as in the table above; the chosen schedule is "
             "simulated again and checked.\n\n",
             kTeamSearchMoves, kTeamSearchThreads);
  fmt::print(out,
             "| Instance | K | rmst ops | rmst makespan | best tree | its ops | its makespan | "
             "its LB | makespan/LB | gain | team speed-up | legal |\n");
  fmt::print(out, "|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---|\n");
  int team3_ok = 0, team8_ok = 0, team_ratio_ok = 0, team_ratio_cells = 0;
  for (const Instance& inst : all) {
    if (!inst.table2) continue;
    int64_t solo = 0;
    for (int32_t k : kTreeTeams) {
      progress.update(done / total, fmt::format("choosing a tree for {}, K = {}", inst.name, k));
      std::vector<sim::TreeTrial> trials;
      planner::PlannerOptions base;
      base.search.iterations = kTeamSearchMoves;
      base.search.threads = kTeamSearchThreads;
      const Plan best = sim::plan_for_makespan(inst.input, base, {.robots = k}, &trials);
      ++done;
      progress.done();
      const auto rmst = std::find_if(trials.begin(), trials.end(),
                                     [](const sim::TreeTrial& t) { return t.tree == "rmst"; });
      // The chosen plan is the fastest trial, fewer operations on ties (the
      // three searched trees share one name).
      const auto chosen =
          std::min_element(trials.begin(), trials.end(), [](const auto& a, const auto& b) {
            return std::pair(a.makespan, a.operations) < std::pair(b.makespan, b.operations);
          });
      if (options.check && !sim::check_plan(best).ok()) ++illegal;
      // The simulator is deterministic, so this is the chosen trial's
      // schedule; judging it keeps the table's every schedule checked.
      const Run again = run(best, {.robots = k}, options);
      const bool legal = again.legal && again.result.schedule.makespan == chosen->makespan;
      illegal += legal ? 0 : 1;
      if (k == 1) solo = chosen->makespan;
      const double team = static_cast<double>(solo) / static_cast<double>(chosen->makespan);
      const double ratio =
          static_cast<double>(chosen->makespan) / static_cast<double>(chosen->lower_bound);
      if (k == 3 && team >= 2.5) ++team3_ok;
      if (k == 8 && team >= 5.0) ++team8_ok;
      ++team_ratio_cells;
      team_ratio_ok += ratio <= 1.3 ? 1 : 0;
      fmt::print(out, "| {} | {} | {} | {} | {} | {} | {} | {} | {:.2f} | {:.2f} | {:.2f} | {} |\n",
                 inst.name, k, rmst->operations, rmst->makespan, chosen->tree, chosen->operations,
                 chosen->makespan, chosen->lower_bound, ratio,
                 static_cast<double>(rmst->makespan) / static_cast<double>(chosen->makespan), team,
                 options.check ? (legal ? "yes" : "NO") : "unchecked");
    }
  }

  fmt::print(out,
             "\nTask size on disney_hall, K = 8: coarser tasks mean fewer allocation "
             "decisions and less parallel work.\n\n");
  fmt::print(out, "| trips per task | tasks | edges | makespan | coordinator s total |\n");
  fmt::print(out, "|---:|---:|---:|---:|---:|\n");
  {
    const HeightMap disney =
        read_structure((std::filesystem::path(options.data_dir) / "disney_hall.txt").string());
    const Plan plan = planner::make_plan(disney);
    for (int32_t size : {1, 2, 4, 8, 16}) {
      sim::SimOptions opts{.robots = 8};
      opts.tasks.max_trips_per_task = size;
      progress.update(done / total, fmt::format("disney_hall, {} trips per task", size));
      const Run r = run(plan, opts, options);
      ++done;
      progress.done();
      illegal += r.legal ? 0 : 1;
      const auto& res = r.result;
      fmt::print(out, "| {} | {} | {} | {} | {:.2f} |\n", size, res.tasks, res.edges,
                 res.schedule.makespan,
                 res.mean_tick_seconds * static_cast<double>(res.schedule.makespan));
    }
  }

  fmt::print(out,
             "\nTrimmed workspaces (--trim): the rmst plan on Algorithm 1's padded workspace "
             "and on the smallest one that holds it, the same actions; makespan with 1 and "
             "8 robots, and each one's LB at K = 8.\n\n");
  fmt::print(out,
             "| Instance | workspace | trimmed | makespan K=1 | trimmed | makespan K=8 | "
             "trimmed | makespan/LB K=8 | trimmed |\n");
  fmt::print(out, "|---|---|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Instance& inst : all) {
    if (!inst.table2) continue;
    progress.update(done / total, fmt::format("{}, trimmed", inst.name));
    const Plan padded = planner::make_plan(inst.input);
    const Plan trimmed = planner::make_plan(inst.input, {.trim = true});
    if (options.check && !sim::check_plan(trimmed).ok()) ++illegal;
    std::array<Run, 4> runs{
        run(padded, {.robots = 1}, options), run(trimmed, {.robots = 1}, options),
        run(padded, {.robots = 8}, options), run(trimmed, {.robots = 8}, options)};
    ++done;
    progress.done();
    for (const Run& r : runs) illegal += r.legal ? 0 : 1;
    auto ratio = [](const Run& r) {
      return static_cast<double>(r.result.schedule.makespan) /
             static_cast<double>(r.result.lower_bound);
    };
    fmt::print(out, "| {} | {}x{} | {}x{} | {} | {} | {} | {} | {:.2f} | {:.2f} |\n", inst.name,
               padded.workspace.rows, padded.workspace.cols, trimmed.workspace.rows,
               trimmed.workspace.cols, runs[0].result.schedule.makespan,
               runs[1].result.schedule.makespan, runs[2].result.schedule.makespan,
               runs[3].result.schedule.makespan, ratio(runs[2]), ratio(runs[3]));
  }

  fmt::print(out,
             "\ntargets: speed-up >= 2.5 at K=3 on {}/{} Table 2 models; >= 5 at K=8 on {}/{}; "
             "makespan <= 1.3 LB for K <= 8 in {}/{} cells; 1-robot makespan within 5% of the "
             "plan's trip ticks: {}; disney_hall K=32 coordinator time per tick that plans a trip: "
             "median {:.3f} ms (target < 1 ms: {}), and over all ticks mean {:.3f} ms, median "
             "{:.4f} ms (most ticks plan nothing); with the tree chosen for the team, team "
             "speed-up >= 2.5 at K=3 on {}/{}, >= 5 at K=8 on {}/{}, makespan <= 1.3 LB for "
             "K <= 8 in {}/{} cells\n",
             speedup3_ok, table2_models, speedup8_ok, table2_models, ratio_ok, ratio_cells,
             honest ? "yes" : "NO", disney_median_ms, disney_median_ms < 1.0 ? "met" : "not met",
             disney_mean_ms, disney_all_median_ms, team3_ok, table2_models, team8_ok, table2_models,
             team_ratio_ok, team_ratio_cells);
  fmt::print(out, "illegal schedules or plans: {}\n", illegal);
  return illegal ? 1 : 0;
}

}  // namespace termes::bench
