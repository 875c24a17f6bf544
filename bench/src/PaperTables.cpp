#include "termes/bench/PaperTables.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <vector>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "termes/core/Progress.hpp"
#include "termes/core/RandomStructure.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/render/Chart.hpp"
#include "termes/render/Svg.hpp"
#include "termes/sim/PlanChecker.hpp"

namespace termes::bench {

namespace {

using planner::TreeKind;
using Clock = std::chrono::steady_clock;

template <class T>
T median(std::vector<T> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The paper's algorithm: Algorithm 3 without phase offsets.
planner::PlannerOptions paper(TreeKind kind) {
  return {.tree = kind, .inner = {.mode = planner::InnerLoop::Paper}};
}

// Plans and (optionally) checks; returns the operation count or -1 if illegal.
int64_t operations(const HeightMap& input, const planner::PlannerOptions& planner_options,
                   const BenchOptions& options, std::ostream& out) {
  const TreeKind kind = planner_options.tree;
  const Plan plan = planner::make_plan(input, planner_options);
  if (options.check) {
    const auto result = sim::check_plan(plan);
    if (!result.ok()) {
      fmt::print(out, "ILLEGAL {} plan: {}\n", planner::tree_name(kind), result.message());
      return -1;
    }
  }
  return plan.operations();
}

struct PaperRow {
  int empty_percent;
  std::array<int, 4> ops;  // TBT, RBR, MST, RMST
};
constexpr std::array<PaperRow, 9> kTable1 = {{{10, {7537, 4139, 1799, 1701}},
                                              {20, {6977, 3691, 1627, 1581}},
                                              {30, {6332, 3712, 2226, 1948}},
                                              {40, {5712, 3760, 1968, 1806}},
                                              {50, {4106, 3138, 1852, 1632}},
                                              {60, {3452, 3108, 1964, 1530}},
                                              {70, {2751, 2445, 1691, 1299}},
                                              {80, {1583, 1465, 1159, 773}},
                                              {90, {812, 812, 770, 552}}}};
constexpr std::array<TreeKind, 4> kTable1Trees = {TreeKind::Tbt, TreeKind::Rbr, TreeKind::Mst,
                                                  TreeKind::Rmst};

}  // namespace

int run_table1(std::ostream& out, const BenchOptions& options) {
  constexpr int kSeeds = 5;
  fmt::print(
      out, "Table 1: 10x10, heights uniform in 1..15, exactly p% empty cells, {} seeds per row.\n",
      kSeeds);
  fmt::print(out,
             "Medians of operations with the paper's inner loop, the paper's numbers in brackets;\n"
             "the last column is rmst with phase offsets.\n\n");
  fmt::print(
      out,
      "| %Empty | sum h | TBT (paper) | RBR (paper) | MST (paper) | RMST (paper) | RMST/RBR | "
      "RMST+offsets |\n");
  fmt::print(out, "|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  int illegal = 0, ordered_rows = 0, ratio_rows = 0, within_25 = 0, cells_compared = 0;
  int rmst_below_mst = 0, instances = 0;
  render::BarChart chart{
      .title = "Table 1: median operations per tree (10x10, heights 1..15), paper's in black",
      .y_label = "operations",
      .series = {"TBT", "RBR", "MST", "RMST", "RMST+offsets"},
      .reference_name = "the paper's number"};
  ProgressLine progress("bench table1");
  for (const PaperRow& row : kTable1) {
    std::array<std::vector<int64_t>, 4> ops;
    std::vector<int64_t> sums, offsets;
    for (int seed = 0; seed < kSeeds; ++seed) {
      progress.update(static_cast<double>(instances) / (kTable1.size() * kSeeds),
                      fmt::format("{}% empty, seed {}", row.empty_percent, seed));
      const HeightMap input =
          random_structure(10, 10, 15, row.empty_percent / 100.0,
                           static_cast<uint64_t>(row.empty_percent * 1000 + seed));
      sums.push_back(sum_of_heights(input));
      for (size_t t = 0; t < kTable1Trees.size(); ++t) {
        const int64_t n = operations(input, paper(kTable1Trees[t]), options, out);
        if (n < 0) ++illegal;
        ops[t].push_back(n);
      }
      offsets.push_back(operations(input, {.tree = TreeKind::Rmst}, options, out));
      if (offsets.back() < 0) ++illegal;
      ++instances;
      if (ops[3].back() < ops[2].back()) ++rmst_below_mst;
    }
    std::array<int64_t, 4> med{};
    for (size_t t = 0; t < 4; ++t) {
      med[t] = median(ops[t]);
      ++cells_compared;
      const double rel = std::abs(static_cast<double>(med[t]) / row.ops[t] - 1.0);
      if (rel <= 0.25) ++within_25;
    }
    const double ratio = static_cast<double>(med[3]) / static_cast<double>(med[1]);
    if (med[0] > med[1] && med[1] > med[2] && med[2] > med[3]) ++ordered_rows;
    if (ratio >= 0.45 && ratio <= 0.65) ++ratio_rows;
    progress.done();
    fmt::print(out, "| {} | {} | {} ({}) | {} ({}) | {} ({}) | {} ({}) | {:.2f} | {} |\n",
               row.empty_percent, median(sums), med[0], row.ops[0], med[1], row.ops[1], med[2],
               row.ops[2], med[3], row.ops[3], ratio, median(offsets));
    chart.categories.push_back(fmt::format("{}% empty", row.empty_percent));
    chart.values.push_back({static_cast<double>(med[0]), static_cast<double>(med[1]),
                            static_cast<double>(med[2]), static_cast<double>(med[3]),
                            static_cast<double>(median(offsets))});
    chart.references.push_back({static_cast<double>(row.ops[0]), static_cast<double>(row.ops[1]),
                                static_cast<double>(row.ops[2]), static_cast<double>(row.ops[3]),
                                -1.0});
  }
  progress.done();
  if (!options.plot.empty()) {
    render::write_picture(render::bar_chart_svg(chart), options.plot);
    fmt::print(out, "plot: {}\n", options.plot);
  }
  fmt::print(out,
             "\nshape: tbt>rbr>mst>rmst in {}/9 rows; rmst/rbr in [0.45,0.65] in {}/9 rows; "
             "rmst<mst on {}/{} instances ({:.0f}%); medians within 25% of the paper: {}/{}\n",
             ordered_rows, ratio_rows, rmst_below_mst, instances,
             100.0 * rmst_below_mst / instances, within_25, cells_compared);
  fmt::print(out, "illegal plans: {}\n", illegal);
  return illegal ? 1 : 0;
}

int run_table2(std::ostream& out, const BenchOptions& options) {
  struct Model {
    const char* file;
    const char* name;
    std::array<int, 4> paper;  // TBT, RBR, MST, RMST; 0 = not in the paper
  };
  const std::array<Model, 10> models = {{
      {"eiffel.txt", "Eiffel Tower (approx.)", {845, 845, 781, 509}},
      {"empire_state.txt", "Empire State (approx.)", {3152, 932, 450, 476}},
      {"taj_mahal.txt", "Taj Mahal (approx.)", {896, 384, 352, 350}},
      {"giza.txt", "Giza Pyramid (exact)", {2752, 680, 680, 680}},
      {"disney_hall.txt", "Disney Hall (approx.)", {11091, 2245, 1493, 1499}},
      {"tower.txt", "single tower h=5", {}},
      {"column_2x2x3.txt", "2x2x3 column", {}},
      {"cube_3x3x3.txt", "3x3x3 cube", {}},
      {"four_towers.txt", "four 3-high towers", {}},
      {"stepped_pyramid.txt", "stepped pyramid", {}},
  }};
  fmt::print(out,
             "Table 2: operations per tree with the paper's inner loop, the paper's numbers in\n"
             "brackets (approximate models differ); then rmst and the best tree with phase "
             "offsets.\n\n");
  fmt::print(out,
             "| Model | Matrix | Max H | sum h | TBT | RBR | MST | RMST | RMST+offsets | best "
             "tree+offsets |\n");
  fmt::print(out, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  int illegal = 0;
  ProgressLine progress("bench table2");
  for (size_t i = 0; i < models.size(); ++i) {
    const Model& m = models[i];
    progress.update(static_cast<double>(i) / models.size(), m.name);
    const auto path = std::filesystem::path(options.data_dir) / m.file;
    const HeightMap input = read_structure(path.string());
    std::array<int64_t, 4> ops{};
    for (size_t t = 0; t < 4; ++t) {
      ops[t] = operations(input, paper(kTable1Trees[t]), options, out);
      if (ops[t] < 0) ++illegal;
    }
    const int64_t rmst_offsets = operations(input, {.tree = TreeKind::Rmst}, options, out);
    if (rmst_offsets < 0) ++illegal;
    int64_t best = INT64_MAX;
    std::string best_name;
    for (TreeKind k : planner::all_tree_kinds()) {
      const int64_t n = operations(input, {.tree = k}, options, out);
      if (n < 0) ++illegal;
      if (n >= 0 && n < best) best = n, best_name = std::string(planner::tree_name(k));
    }
    auto cell = [&](size_t t) {
      return m.paper[t] ? fmt::format("{} ({})", ops[t], m.paper[t]) : fmt::format("{}", ops[t]);
    };
    progress.done();
    fmt::print(out, "| {} | {}x{} | {} | {} | {} | {} | {} | {} | {} | {} {} |\n", m.name,
               input.rows(), input.cols(), input.maxCoeff(), sum_of_heights(input), cell(0),
               cell(1), cell(2), cell(3), rmst_offsets, best, best_name);
  }
  fmt::print(out, "illegal plans: {}\n", illegal);
  return illegal ? 1 : 0;
}

int run_scale(std::ostream& out, const BenchOptions& options, const std::string& self) {
  int illegal = 0;
  {
    // rmst on 10x10 H15 (50 % empty): median over many repetitions.
    const HeightMap input = random_structure(10, 10, 15, 0.5, 42);
    std::vector<double> t;
    for (int rep = 0; rep < 201; ++rep) {
      const auto t0 = Clock::now();
      const Plan plan = planner::make_plan(input, {.tree = TreeKind::Rmst});
      t.push_back(seconds_since(t0));
      if (rep == 0 && options.check && !sim::check_plan(plan).ok()) ++illegal;
    }
    fmt::print(out, "rmst 10x10 H15 50% empty: median {:.3f} ms over {} runs (target < 1 ms)\n",
               median(t) * 1e3, t.size());
  }
  {
    const HeightMap input = random_structure(200, 200, 15, 0.5, 7);
    std::vector<double> t;
    int64_t ops = 0;
    for (int rep = 0; rep < 5; ++rep) {
      const auto t0 = Clock::now();
      const Plan plan = planner::make_plan(input, {.tree = TreeKind::Rmst});
      t.push_back(seconds_since(t0));
      ops = plan.operations();
    }
    fmt::print(
        out,
        "rmst 200x200 H15 50% empty: median {:.3f} s over {} runs, {} operations (target < 1 s)\n",
        median(t), t.size(), ops);
  }
  {
    // The real command line on 1000x1000, as a child process.
    const auto dir =
        std::filesystem::temp_directory_path() / fmt::format("termes-scale-{}", getpid());
    std::filesystem::create_directories(dir);
    const std::string in = (dir / "big.txt").string(), plan_path = (dir / "big-plan.json").string();
    {
      std::ofstream f(in);
      f << format_structure(random_structure(1000, 1000, 15, 0.5, 1));
    }
    const auto t0 = Clock::now();
    const pid_t pid = fork();
    if (pid == 0) {
      execl(self.c_str(), self.c_str(), "plan", in.c_str(), "--tree", "rmst", "-o",
            plan_path.c_str(), "--quiet", static_cast<char*>(nullptr));
      _exit(127);
    }
    int status = 0;
    rusage usage{};
    wait4(pid, &status, 0, &usage);
    const double wall = seconds_since(t0);
    const auto bytes =
        std::filesystem::exists(plan_path) ? std::filesystem::file_size(plan_path) : 0;
    fmt::print(out,
               "termes plan 1000x1000 H15 50% empty (rmst, checked, JSON written): {:.2f} s wall, "
               "peak RSS {:.2f} GiB, "
               "{:.0f} MiB of JSON, exit {} (target < 10 s, < 4 GiB)\n",
               wall, static_cast<double>(usage.ru_maxrss) / (1024.0 * 1024.0),
               static_cast<double>(bytes) / (1 << 20),
               WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ++illegal;
    std::filesystem::remove_all(dir);
  }
  return illegal ? 1 : 0;
}

}  // namespace termes::bench
