// termes: the command line. Each subcommand is a thin shell over the
// libraries; every plan is checked before it is written unless --no-check.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>

#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <CLI/CLI.hpp>

#include "termes/bench/PaperTables.hpp"
#include "termes/core/InputError.hpp"
#include "termes/core/Limits.hpp"
#include "termes/core/PlanFile.hpp"
#include "termes/core/Progress.hpp"
#include "termes/core/RandomStructure.hpp"
#include "termes/core/ScheduleFile.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/planner/BlockReuse.hpp"
#include "termes/planner/ExactSolver.hpp"
#include "termes/planner/LowerBounds.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/Reconfiguration.hpp"
#include "termes/render/Render.hpp"
#include "termes/sim/CheckedPlan.hpp"
#include "termes/sim/MakespanObjective.hpp"
#include "termes/sim/PlanChecker.hpp"
#include "termes/sim/RestartSafety.hpp"
#include "termes/sim/ScheduleChecker.hpp"
#include "termes/sim/Simulator.hpp"

#ifdef TERMES_WITH_DDS
#include "termes/coordinator_node/CoordinatorNode.hpp"
#include "termes/dashboard/Dashboard.hpp"
#include "termes/dds/Participant.hpp"
#include "termes/robot_agent/Agent.hpp"
#include "termes/world_node/Launch.hpp"
#include "termes/world_node/WorldNode.hpp"
#endif

#ifndef TERMES_DATA_DIR
#define TERMES_DATA_DIR "data"
#endif

namespace {

using namespace termes;

constexpr int kExitViolation = 1;
constexpr int kExitBadInput = 2;

// Prints a summary given as "key=value key=value ...": as it is, or with
// --json as one JSON object (numbers bare, everything else quoted), so
// scripts need no parsing of their own.
void print_summary(std::ostream& out, const std::string& line, bool json) {
  if (!json) {
    out << line << '\n';
    return;
  }
  std::string obj = "{";
  size_t pos = 0;
  while (pos < line.size()) {
    const size_t end = std::min(line.find(' ', pos), line.size());
    const std::string item = line.substr(pos, end - pos);
    pos = end + 1;
    const size_t eq = item.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    char* stop = nullptr;
    const double number = std::strtod(value.c_str(), &stop);
    const bool bare = !value.empty() && *stop == '\0' && std::isfinite(number);
    obj += fmt::format("{}\"{}\":{}", obj.size() > 1 ? "," : "", key,
                       bare ? value : "\"" + value + "\"");
  }
  out << obj << "}\n";
}

std::string self_path(const char* argv0) {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(argv0) : p.string();
}

struct PlanArgs {
  std::string input;
  std::string tree = std::string(planner::tree_name(planner::PlannerOptions{}.tree));
  std::string inner = "offsets";
  std::string output;
  bool no_check = false;
  bool quiet = false;
  bool json = false;
  std::string from;
  bool reuse = false;
  int64_t reservoir = -1;
  planner::PlannerOptions options;
};

int run_plan(const PlanArgs& args) {
  const planner::TreeKind kind = planner::tree_kind_or_throw(args.tree);
  const HeightMap input = read_structure(args.input);
  planner::PlannerOptions options = args.options;
  options.tree = kind;
  options.inner.mode =
      args.inner == "paper" ? planner::InnerLoop::Paper : planner::InnerLoop::PhaseOffsets;
  const auto t0 = std::chrono::steady_clock::now();
  planner::PlanReport report;
  // A searched tree takes its whole time limit: show how much is left.
  std::atomic<bool> planning{true};
  std::thread ticker;
  if (kind == planner::TreeKind::Search && !args.quiet && options.search.iterations == 0 &&
      options.search.time_limit_seconds >= 1) {
    ticker = std::thread([&planning, limit = options.search.time_limit_seconds] {
      ProgressLine line("searching trees");
      const auto start = std::chrono::steady_clock::now();
      while (planning) {
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        line.update(std::min(1.0, t / limit));
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    });
  }
  struct JoinTicker {
    std::atomic<bool>& flag;
    std::thread& thread;
    ~JoinTicker() {
      flag = false;
      if (thread.joinable()) thread.join();
    }
  } join_ticker{planning, ticker};
  Plan plan = args.from.empty()
                  ? planner::make_plan(input, options, &report)
                  : planner::plan_reconfiguration(read_structure(args.from), input, options);
  planning = false;
  if (ticker.joinable()) ticker.join();
  std::string reuse_line;
  if (args.reuse) {
    const auto before = planner::travel_stats(plan);
    const int64_t chains = planner::short_circuit(plan);
    const auto after = planner::travel_stats(plan);
    reuse_line = fmt::format("reuse: carried={} trips={}->{} distance={}->{}\n", chains,
                             before.trips, after.trips, before.distance, after.distance);
  }
  if (args.reservoir >= 0) {
    const auto stats = planner::travel_stats(plan);
    if (stats.peak_blocks > args.reservoir)
      throw InputError("--reservoir",
                       fmt::format("{} blocks are too few: the plan has {} blocks out of the "
                                   "reservoir at once, after action {}",
                                   args.reservoir, stats.peak_blocks, stats.peak_after));
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::string checked = "no";
  if (!args.no_check) {
    const auto result = sim::check_plan(plan);
    if (!result.ok()) {
      // A planner bug, never the user's: refuse to write an illegal plan.
      fmt::print(stderr, "termes: internal error: the {} plan is illegal: {}\n", args.tree,
                 result.message());
      return 3;
    }
    checked = result.reachability_checked ? "yes" : "yes(routes)";
  }
  if (!args.output.empty()) write_plan(plan, args.output);
  if (!args.quiet) {
    const std::string ratio = plan.lower_bound
                                  ? fmt::format("{:.3f}", static_cast<double>(plan.operations()) /
                                                              static_cast<double>(plan.lower_bound))
                                  : (plan.operations() ? "inf" : "1.000");
    auto& out = args.output == "-" ? std::cerr : std::cout;
    print_summary(
        out,
        fmt::format("tree={} operations={} adds={} removes={} lower_bound={} ratio={} "
                    "workspace={}x{} time_ms={:.3f} checked={}",
                    plan.tree, plan.operations(), plan.adds(), plan.removes(), plan.lower_bound,
                    ratio, plan.workspace.rows, plan.workspace.cols, ms, checked),
        args.json);
    out << reuse_line;
    if (report.search)
      fmt::print(
          out, "search: seed_operations={} operations={} iterations={} threads={} status={}\n",
          report.search->seed_cost, plan.operations(), report.search->iterations,
          report.search->threads,
          report.search->status == planner::SearchStatus::Improved ? "improved" : "no-improvement");
  }
  return 0;
}

int run_optimal(const std::string& path, const std::string& output,
                const planner::ExactOptions& options) {
  const HeightMap input = read_structure(path);
  const planner::ExactResult result = planner::solve_optimal(input, options);
  if (result.status != planner::ExactStatus::Optimal) {
    fmt::print(stderr, "termes: optimal: {}\n", result.message);
    return result.status == planner::ExactStatus::TooLarge ? kExitBadInput : 4;
  }
  const auto verdict = sim::check_plan(result.plan);
  if (!verdict.ok()) {
    fmt::print(stderr, "termes: internal error: the optimal plan is illegal: {}\n",
               verdict.message());
    return 3;
  }
  int64_t best = INT64_MAX;
  std::string best_name;
  for (auto k : planner::all_tree_kinds()) {
    const int64_t n = planner::make_plan(input, {.tree = k}).operations();
    if (n < best) best = n, best_name = std::string(planner::tree_name(k));
  }
  if (!output.empty()) write_plan(result.plan, output);
  fmt::print("optimal operations={} expanded={} best_tree={} ({}) lower_bound={} checked=yes\n",
             result.operations, result.expanded, best, best_name,
             planner::lower_bounds(input).best());
  return 0;
}

int run_check(const std::string& path, const std::string& reachability) {
  sim::PlanCheckOptions options;
  if (reachability == "always")
    options.reachability = sim::PlanCheckOptions::Reachability::Always;
  else if (reachability == "never")
    options.reachability = sim::PlanCheckOptions::Reachability::Never;
  const Plan plan = read_plan(path);
  const auto result = sim::check_plan(plan, options);
  if (!result.ok()) {
    fmt::print("illegal: {}\n", result.message());
    return kExitViolation;
  }
  // The file's lower bound is its own claim; the checker does not verify it.
  fmt::print(
      "legal: operations={} adds={} removes={} start={} claimed_lower_bound={} reachability={}\n",
      plan.operations(), plan.adds(), plan.removes(), plan.initial ? "initial" : "empty",
      plan.lower_bound, result.reachability_checked ? "checked" : "skipped");
  return 0;
}

int run_check_schedule(const std::string& path, bool require_restart_safe) {
  const Schedule schedule = read_schedule(path);
  const auto result = sim::check_schedule(schedule);
  if (!result.ok()) {
    fmt::print("illegal: {}\n", result.message());
    return kExitViolation;
  }
  fmt::print("legal: makespan={} operations={} robots={} events={} start={}\n", result.makespan,
             result.operations, schedule.robots, schedule.events.size(),
             schedule.initial ? "initial" : "empty");
  // Legal, but would a restart (or a lost robot) at some tick strand a robot?
  if (const auto s = sim::first_stranding(schedule)) {
    fmt::print(
        "restart-safe: no: at tick {} robot {} stands on ({}, {}) at height {} with no walk "
        "off the grid on the heights then\n",
        s->tick, s->robot, schedule.workspace.row(s->cell), schedule.workspace.col(s->cell),
        s->height);
    return require_restart_safe ? kExitViolation : 0;
  }
  fmt::print("restart-safe: yes\n");
  return 0;
}

struct SimArgs {
  std::string input;
  int32_t robots = 1;
  std::string tree = std::string(planner::tree_name(planner::PlannerOptions{}.tree));
  std::string objective = "ops";
  std::string order = "faster";
  std::string output;
  bool no_check = false;
  bool quiet = false;
  bool json = false;
  std::vector<std::string> leave;
  std::vector<int64_t> join;
  std::vector<int64_t> restart;
  sim::SimOptions options;
  planner::PlannerOptions planner;
};

// A structure file or a termes-plan/1 file, told apart by its first byte.
#ifdef TERMES_WITH_DDS
/// The plan of `input` (a structure, planned on `tree`, or a plan file) on
/// its trimmed workspace, checked, written to a fresh file whose path it
/// returns: termes launch --trim, so that world and coordinator get one plan.
std::string write_trimmed_plan(const std::string& input, const std::string& tree) {
  Plan plan;
  if (is_plan_file(input)) {
    if (!tree.empty())
      throw InputError("--tree", "a plan file has its tree already; give a structure instead");
    plan = sim::read_checked_plan(input, true);
  } else {
    plan = sim::make_checked_plan(
        read_structure(input),
        {.tree = planner::tree_kind_or_throw(tree.empty() ? "rmst" : tree), .trim = true});
  }
  const std::string path = (std::filesystem::temp_directory_path() /
                            fmt::format("termes-launch-{}-trimmed.json", ::getpid()))
                               .string();
  write_plan(plan, path);
  return path;
}
#endif

/// --order of termes sim and termes coordinator (checked by CLI11 first).
sim::TaskOrder task_order(const std::string& name) {
  return name == "urgency"  ? sim::TaskOrder::Urgency
         : name == "layers" ? sim::TaskOrder::Layers
                            : sim::TaskOrder::Faster;
}

int run_sim(SimArgs args, bool tree_given) {
  for (const std::string& spec : args.leave) {  // TICK:ROBOT
    const auto colon = spec.find(':');
    sim::TeamChange c{.kind = sim::TeamChange::Kind::Leave};
    try {
      if (colon == std::string::npos) throw std::invalid_argument(spec);
      c.tick = std::stoll(spec.substr(0, colon));
      c.robot = std::stoi(spec.substr(colon + 1));
    } catch (const std::exception&) {
      throw InputError("--leave", fmt::format("\"{}\" is not TICK:ROBOT", spec));
    }
    if (c.tick < 0 || c.robot < 0 || c.robot >= limits::kMaxRobots)
      throw InputError("--leave", fmt::format("\"{}\": tick or robot out of range", spec));
    args.options.changes.push_back(c);
  }
  for (int64_t t : args.join) args.options.changes.push_back({t, sim::TeamChange::Kind::Join});
  for (int64_t t : args.restart)
    args.options.changes.push_back({t, sim::TeamChange::Kind::Restart});
  const int32_t team = args.robots + static_cast<int32_t>(args.join.size());
  for (const auto& c : args.options.changes)
    if (c.robot >= team)
      throw InputError("--leave", fmt::format("robot {} never exists (team of {})", c.robot, team));
  args.options.robots = args.robots;
  args.options.order = task_order(args.order);

  Plan plan;
  std::vector<sim::TreeTrial> trials;
  if (is_plan_file(args.input)) {
    if (tree_given || args.objective != "ops")
      throw InputError("--tree", "a plan file has its tree already; give a structure instead");
    plan = sim::read_checked_plan(args.input, args.planner.trim);
  } else {
    const HeightMap input = read_structure(args.input);
    if (args.objective == "makespan") {
      if (tree_given)
        throw InputError("--tree", "--objective makespan chooses the tree itself; drop --tree");
      plan = sim::plan_for_makespan(input, args.planner, args.options, &trials);
    } else {
      planner::PlannerOptions po = args.planner;
      po.tree = planner::tree_kind_or_throw(args.tree);
      plan = sim::make_checked_plan(input, po);
    }
  }
  sim::require_team_plan(plan, args.input);

  sim::SimResult res;
  try {
    res = sim::simulate(plan, args.options);
  } catch (const std::invalid_argument& e) {  // every robot left with work still to do
    throw InputError("--leave", e.what());
  }
  std::string checked = "no", restart_safe = "unchecked";
  if (!args.no_check) {
    const auto verdict = sim::check_schedule(res.schedule);
    if (!verdict.ok()) {
      fmt::print(stderr, "termes: internal error: the schedule is illegal: {}\n",
                 verdict.message());
      return 3;
    }
    checked = "yes";
    // Legal is required; that no restart could strand a robot is reported.
    restart_safe = sim::first_stranding(res.schedule) ? "no" : "yes";
  }
  if (!args.output.empty()) write_schedule(res.schedule, args.output);
  if (args.quiet) return 0;
  sim::SimOptions solo = args.options;
  solo.robots = 1;
  solo.changes.clear();
  const int64_t solo_makespan = args.robots == 1 && args.options.changes.empty()
                                    ? res.schedule.makespan
                                    : sim::simulate(plan, solo).schedule.makespan;
  auto& out = args.output == "-" ? std::cerr : std::cout;
  for (const auto& t : trials)
    fmt::print(out, "trial: tree={} operations={} makespan={}\n", t.tree, t.operations, t.makespan);
  const auto ratio = [](int64_t a, int64_t b) {
    return b ? fmt::format("{:.3f}", static_cast<double>(a) / static_cast<double>(b))
             : std::string("inf");
  };
  print_summary(
      out,
      fmt::format(
          "robots={} tree={} operations={} makespan={} makespan_lb={} ratio={} "
          "uncongested={} makespan_1={} speedup={} plan_ticks={} tasks={} "
          "critical_path={} "
          "reassignments={} resumptions={} quiet_waits={} convoys={} retreats={} "
          "overtakes={} trains={} train_trips={} restart_safe_delays={} idle_ticks={} order={} "
          "candidates={} "
          "coordinator_ms_per_tick={:.4f} planning_tick_ms_median={:.4f} checked={} "
          "restart_safe={}",
          res.schedule.robots, plan.tree, res.operations, res.schedule.makespan, res.lower_bound,
          ratio(res.schedule.makespan, res.lower_bound), res.uncongested, solo_makespan,
          ratio(solo_makespan, res.schedule.makespan), res.plan_ticks, res.tasks,
          res.critical_path_ticks, res.stats.reassignments, res.resumptions, res.stats.quiet_waits,
          res.stats.convoys, res.stats.retreats, res.stats.overtakes, res.stats.trains,
          res.stats.train_trips, res.stats.restart_safe_delays, res.stats.idle_ticks,
          res.order == sim::TaskOrder::Layers ? "layers" : "urgency", res.candidates,
          res.mean_tick_seconds * 1e3, res.median_planning_tick_seconds * 1e3, checked,
          restart_safe),
      args.json);
  return 0;
}

#ifdef TERMES_WITH_DDS
/// --domain, --profile, --max-seconds and --partition of every fleet node.
/// --http and --http-token (the live dashboard, termes::dashboard). A bad
/// address is a parse error, so exit status 2 with its reason.
void add_http_options(CLI::App* app, std::string& address, std::string& token) {
  app->add_option("--http", address,
                  "Serve the live dashboard at HOST:PORT (e.g. 127.0.0.1:8080; HOST defaults to "
                  "127.0.0.1)")
      ->check(CLI::Validator(
          [](std::string& value) {
            try {
              termes::dashboard::parse_http_address(value);
              return std::string();
            } catch (const std::invalid_argument& e) {
              return std::string(e.what());
            }
          },
          ""))
      ->type_name("HOST:PORT");
  app->add_option("--http-token", token,
                  std::string("Token that lets the dashboard pause and resume the build "
                              "(Authorization: Bearer TOKEN); default $") +
                      termes::dashboard::kTokenVariable + "; none = read-only")
      ->type_name("TOKEN");
}

void add_node_options(CLI::App* app, termes::dds::NodeOptions& node) {
  app->add_option("--domain", node.domain, "DDS domain id")
      ->check(CLI::Range(0u, termes::dds::kMaxDomainId))
      ->capture_default_str();
  app->add_option("--profile", node.profile,
                  "Transport: default (shared memory + UDP), loopback (UDP on 127.0.0.1), or a "
                  "Fast DDS XML file with participant profile termes_participant (deploy/profiles)")
      ->capture_default_str();
  app->add_option("--max-seconds", node.max_seconds, "Stop after this many seconds (0 = never)")
      ->check(CLI::Range(0.0, 1e7))
      ->capture_default_str();
  app->add_option("--partition", node.partition, "DDS partition (empty = the default one)");
}

/// --security-dir and --identity (DDS Security, deploy/security/README.md).
void add_security_options(CLI::App* app, termes::dds::NodeOptions& node,
                          const std::string& identity) {
  node.identity = identity;
  app->add_option("--security-dir", node.security_dir,
                  "DDS Security: the folder deploy/security/make-certs.sh wrote (CA, governance, "
                  "one subfolder per identity)");
  app->add_option("--identity", node.identity,
                  "Identity subfolder of --security-dir (default: " +
                      (identity.empty() ? std::string("agent-ID-LAST") : identity) + ")");
}
#endif

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "termes: plans for teams of TERMES construction robots (Kumar, Jung & Koenig, ICAPS 2014)"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand");

  PlanArgs plan_args;
  auto* plan = app.add_subcommand("plan", "Plan a structure and print one summary line");
  plan->add_option("input", plan_args.input, "Structure file (rows of heights; '-' = stdin)")
      ->required();
  plan->add_option("--tree", plan_args.tree, "Spanning tree strategy: " + planner::tree_names())
      ->capture_default_str();
  plan->add_option("-o,--output", plan_args.output,
                   "Write the termes-plan/1 JSON here ('-' = stdout)");
  plan->add_flag("--no-check", plan_args.no_check,
                 "Skip the independent plan checker (for huge runs)");
  plan->add_flag("-q,--quiet", plan_args.quiet, "Do not print the summary line");
  plan->add_flag("--json", plan_args.json, "Print the summary as one JSON object");
  plan->add_option("--inner", plan_args.inner,
                   "Inner loop: offsets (phase offsets) or paper (Algorithm 3)")
      ->check(CLI::IsMember({"offsets", "paper"}))
      ->capture_default_str();
  plan->add_option("--from", plan_args.from,
                   "Reconfigure: start from this structure (same size) instead of empty");
  plan->add_flag("--trim", plan_args.options.trim,
                 "Shrink the workspace to the cells the plan uses and a ring of ground around "
                 "them: the reservoir comes closer, walks get shorter, the actions stay");
  plan->add_flag("--reuse", plan_args.reuse,
                 "Carry removed blocks straight to the next drop-off where that is shorter");
  plan->add_option("--reservoir", plan_args.reservoir,
                   "Blocks in the reservoir (default: unlimited)")
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 50));
  auto& search = plan_args.options.search;
  plan->add_option("--time-limit", search.time_limit_seconds,
                   "search: wall-clock budget in seconds")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  plan->add_option(
          "--iterations", search.iterations,
          "search: moves per thread instead of a time limit (deterministic for fixed --threads)")
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 40))
      ->capture_default_str();
  plan->add_option("--seed", search.seed, "search: random seed")->capture_default_str();
  plan->add_option("--threads", search.threads, "search: threads (0 = one per core)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();

  std::string check_path, reachability = "auto";
  auto* check =
      app.add_subcommand("check", "Check a plan file: exit 0 if legal, 1 with the first violation");
  check->add_option("plan", check_path, "termes-plan/1 JSON file ('-' = stdin)")->required();
  check->add_option("--reachability", reachability, "BFS reachability check: auto, always or never")
      ->check(CLI::IsMember({"auto", "always", "never"}))
      ->capture_default_str();

  std::string schedule_path;
  auto* check_sched = app.add_subcommand(
      "check-schedule",
      "Check a multi-robot schedule: exit 0 if legal, 1 with the first violation");
  bool require_restart_safe = false;
  check_sched->add_flag("--restart-safe", require_restart_safe,
                        "Exit 1 as well if a restart at some tick would find a robot with no walk "
                        "off the grid");
  check_sched->add_option("schedule", schedule_path, "termes-schedule/1 JSON file ('-' = stdin)")
      ->required();

  SimArgs sim_args;
  auto* simc = app.add_subcommand(
      "sim", "Run a team of robots on a structure or plan, in ticks, and print the makespan");
  simc->add_option("input", sim_args.input, "Structure file, or a termes-plan/1 file")->required();
  simc->add_option("-k,--robots", sim_args.robots, "Robots at the start")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  auto* sim_tree = simc->add_option("--tree", sim_args.tree,
                                    "Tree strategy for a structure: " + planner::tree_names())
                       ->capture_default_str();
  simc->add_option("--objective", sim_args.objective,
                   "ops: the --tree plan; makespan: try every tree, keep the fastest team")
      ->check(CLI::IsMember({"ops", "makespan"}))
      ->capture_default_str();
  simc->add_option("--task-size", sim_args.options.tasks.max_trips_per_task,
                   "Most trips per task (coarser tasks: cheaper allocation, less parallel work)")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  simc->add_option("--convoy-leaders", sim_args.options.coordinator.convoy_leaders,
                   "Robots on the grid that one tick's trips may ask to wait for them (convoys); "
                   "0 = none")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  simc->add_option("--convoy-retreat", sim_args.options.coordinator.convoy_retreat_steps,
                   "Most moves a convoy's leader may walk on up a one-lane ramp to wait out of "
                   "the way; below 2, it waits on its cell or a neighbour")
      ->check(CLI::Range(0, 16))
      ->capture_default_str();
  simc->add_flag("!--no-convoy-pairs", sim_args.options.coordinator.convoy_pairs,
                 "Never let two leaders retreat together for the robot behind them");
  simc->add_flag("!--no-overtakes", sim_args.options.coordinator.overtakes,
                 "Never plan a trip ahead of a robot still in the reservoir, with that robot's "
                 "trip planned again behind it");
  simc->add_flag("!--no-trains", sim_args.options.coordinator.trains,
                 "Never send robots free now or soon up a one-lane ramp together for a chain "
                 "of blocks, each standing on the one before, the deepest robot in the lane first");
  simc->add_option("--train-max", sim_args.options.coordinator.train_max,
                   "Most blocks, and robots, in one train")
      ->check(CLI::Range(2, 64))
      ->capture_default_str();
  simc->add_option("--overtake-group", sim_args.options.coordinator.overtake_group,
                   "Most robots still in the reservoir that one trip may overtake at once (the "
                   "robots for a chain's last blocks before its own)")
      ->check(CLI::Range(1, 4))
      ->capture_default_str();
  simc->add_option("--order", sim_args.order,
                   "Ready tasks by critical-path urgency, by layers (adds lowest first, removes "
                   "highest first), or faster: simulate both, each with 4 candidate tasks per "
                   "free robot and with 1, and keep the shortest")
      ->check(CLI::IsMember({"urgency", "layers", "faster"}))
      ->capture_default_str();
  simc->add_option("-o,--output", sim_args.output,
                   "Write the termes-schedule/1 JSON here ('-' = stdout)");
  simc->add_option("--leave", sim_args.leave,
                   "TICK:ROBOT - the robot leaves when next back in the reservoir after TICK");
  simc->add_option("--join", sim_args.join, "TICK - a new robot joins at TICK")
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 40));
  simc->add_option("--restart", sim_args.restart,
                   "TICK - the coordinator restarts at TICK and resumes from the world as it is")
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 40));
  simc->add_flag("--trim", sim_args.planner.trim,
                 "Run the plan on the smallest workspace that holds it (see termes plan --trim)");
  simc->add_flag("--no-check", sim_args.no_check, "Skip the independent schedule checker");
  simc->add_flag("-q,--quiet", sim_args.quiet, "Do not print the summary line");
  simc->add_flag("--json", sim_args.json, "Print the summary as one JSON object");
  simc->add_option("--time-limit", sim_args.planner.search.time_limit_seconds,
                   "search tree: wall-clock budget in seconds")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();

  bench::BenchOptions bench_options{TERMES_DATA_DIR, true};
  std::string table;
  auto* benchc = app.add_subcommand("bench", "Reproduce the paper's tables and the speed targets");
  benchc->add_option("table", table, "table1, table2, scale, quality or robots")
      ->required()
      ->check(CLI::IsMember({"table1", "table2", "scale", "quality", "robots"}));
  benchc->add_option("--data", bench_options.data_dir, "Folder of bundled structures")
      ->capture_default_str();
  benchc
      ->add_option("--time-limit", bench_options.search_seconds,
                   "quality: seconds per tree search (robots searches a fixed number of moves)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  benchc->add_option("--instances", bench_options.instances, "quality: instances per 15x15 row")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  benchc->add_option("--plot", bench_options.plot,
                     "table1 and robots: also draw the results to FILE.svg or FILE.png");
  bool bench_no_check = false;
  benchc->add_flag("--no-check", bench_no_check, "Do not check every plan");

  std::string optimal_input, optimal_out;
  planner::ExactOptions exact_options;
  auto* optimal = app.add_subcommand(
      "optimal",
      "Exact optimum by A* for tiny instances (exit 2 if too large, 4 if out of budget)");
  optimal->add_option("input", optimal_input, "Structure file ('-' = stdin)")->required();
  optimal->add_option("-o,--output", optimal_out, "Write the optimal plan here");
  optimal
      ->add_option("--time-limit", exact_options.time_limit_seconds,
                   "Give up after this many seconds")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  optimal
      ->add_option("--max-expansions", exact_options.max_expansions,
                   "Give up after this many states")
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 40))
      ->capture_default_str();

  std::string render_input, render_out;
  int64_t render_at = -1;
  auto* renderc = app.add_subcommand(
      "render", "Draw a structure, a plan part-way or a schedule at a tick (SVG or PNG)");
  renderc->add_option("input", render_input, "Structure, termes-plan/1 or termes-schedule/1 file")
      ->required();
  renderc
      ->add_option("--at", render_at,
                   "Plan: the state after this many actions; schedule: at this tick")
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 40));
  renderc->add_option("-o,--output", render_out, "FILE.svg or FILE.png ('-' = SVG on stdout)")
      ->required();
  std::string replay_input, replay_out;
  auto* replayc = app.add_subcommand(
      "replay", "Write a self-contained HTML page that plays a schedule tick by tick (offline)");
  replayc->add_option("schedule", replay_input, "termes-schedule/1 file")->required();
  replayc->add_option("-o,--output", replay_out, "The HTML file")->required();

  int32_t gen_rows = 10, gen_cols = 10, gen_height = 15;
  double gen_empty = 0.5;
  uint64_t gen_seed = 1;
  std::string gen_out = "-";
  auto* gen =
      app.add_subcommand("generate", "Write a random structure (the paper's Table 1 recipe)");
  gen->add_option("--rows", gen_rows, "Rows")->check(CLI::Range(1, 10000))->capture_default_str();
  gen->add_option("--cols", gen_cols, "Columns")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  gen->add_option("--max-height", gen_height, "Heights are uniform in 1..max")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  gen->add_option("--empty", gen_empty, "Fraction of empty cells")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  gen->add_option("--seed", gen_seed, "Random seed")->capture_default_str();
  gen->add_option("-o,--output", gen_out, "Output file ('-' = stdout)")->capture_default_str();

#ifdef TERMES_WITH_DDS
  // The fleet (issue 5): thin shells over the node libraries.
  world_node::WorldOptions world_options;
  auto* worldc = app.add_subcommand(
      "world",
      "The simulated world as a DDS node: judges and applies every tick (deploy/FLEET.md)");
  worldc->add_option("input", world_options.input, "Structure file, or a termes-plan/1 file")
      ->required();
  worldc->add_option("--state", world_options.state_file,
                     "Save the state here after every tick; start from it if it exists");
  add_node_options(worldc, world_options.node);
  add_security_options(worldc, world_options.node, "world");

  coordinator_node::CoordinatorNodeOptions coord_options;
  auto* coordc = app.add_subcommand(
      "coordinator", "Drive a build over DDS: assignments out, results in (deploy/FLEET.md)");
  coordc->add_option("input", coord_options.input, "Structure file, or a termes-plan/1 file")
      ->required();
  coordc
      ->add_option("--tree", coord_options.tree,
                   "Tree strategy for a structure: " + planner::tree_names())
      ->capture_default_str();
  coordc->add_option("--task-size", coord_options.tasks.max_trips_per_task, "Most trips per task")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  coordc
      ->add_option("--max-ticks", coord_options.max_ticks,
                   "Give up after this many ticks (0 = 4 x the plan's ticks + 1000)")
      ->check(CLI::Range(int64_t{0}, limits::kMaxMakespan))
      ->capture_default_str();
  coordc->add_option("--schedule", coord_options.schedule,
                     "Write the issued events as a checked termes-schedule/1 file");
  std::string coord_order = "faster";
  coordc
      ->add_option("--order", coord_order,
                   "Ready tasks by urgency, by layers, or faster: simulate both with the robots "
                   "there at the start and keep the shorter")
      ->check(CLI::IsMember({"urgency", "layers", "faster"}))
      ->capture_default_str();
  coordc
      ->add_option("--expect-robots", coord_options.expect_robots,
                   "--order faster simulates at least this many robots")
      ->check(CLI::Range(0, limits::kMaxRobots))
      ->capture_default_str();
  add_node_options(coordc, coord_options.node);
  std::string coord_http;
  add_http_options(coordc, coord_http, coord_options.http_token);
  add_security_options(coordc, coord_options.node, "coordinator");

  robot_agent::AgentOptions agent_options;
  auto* agentc = app.add_subcommand(
      "agent", "Simulated robots as one DDS participant, one keyed instance each");
  agentc->add_option("--id", agent_options.first_id, "Id of the first robot")
      ->check(CLI::Range(0, limits::kMaxRobots - 1))
      ->required();
  agentc->add_option("--count", agent_options.count, "Robots in this process (ids id..id+count-1)")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  agentc
      ->add_option("--time-scale", agent_options.time_scale,
                   "Wall seconds per modelled second (0 = instant; TERMES durations: move 7.6 "
                   "s, climb up 19.0, climb down 10.9, turn 6.4, pick up 5.6, place 21.6)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  add_node_options(agentc, agent_options.node);
  add_security_options(agentc, agent_options.node, "");

  world_node::LaunchOptions launch_options;
  auto* launchc = app.add_subcommand(
      "launch", "World, coordinator and agents as processes on this host; prints the result");
  launchc->add_option("input", launch_options.input, "Structure file, or a termes-plan/1 file")
      ->required();
  launchc->add_option("-k,--robots", launch_options.robots, "Robots")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  launchc
      ->add_option("--agents", launch_options.agents,
                   "Agent processes (0 = one per robot, at most 8)")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  launchc->add_option("--time-scale", launch_options.time_scale, "Passed to the agents")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  launchc->add_flag("--json", launch_options.json, "Print the results as one JSON object");
  std::string launch_tree, launch_schedule;
  launchc->add_option("--tree", launch_tree, "Passed to the coordinator");
  std::string launch_order = "faster";
  launchc->add_option("--order", launch_order, "Passed to the coordinator")
      ->check(CLI::IsMember({"urgency", "layers", "faster"}))
      ->capture_default_str();
  launchc->add_option("--schedule", launch_schedule,
                      "Passed to the coordinator: write the checked schedule here");
  bool launch_trim = false;
  launchc->add_flag("--trim", launch_trim,
                    "Plan once on the smallest workspace that holds the plan (see termes plan "
                    "--trim) and give that plan to world and coordinator");
  add_node_options(launchc, launch_options.node);
  add_http_options(launchc, launch_options.http, launch_options.http_token);
  launchc->add_flag("--secure", launch_options.secure,
                    "DDS Security for every node: with --security-dir, its files; without, a "
                    "fresh CA and identities for this launch only");
  launchc->add_option("--security-dir", launch_options.node.security_dir,
                      "DDS Security files from deploy/security/make-certs.sh (implies --secure)");
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  try {
    if (*plan) return run_plan(plan_args);
    if (*check) return run_check(check_path, reachability);
    if (*check_sched) return run_check_schedule(schedule_path, require_restart_safe);
    if (*simc) return run_sim(sim_args, sim_tree->count() > 0);
    if (*benchc) {
      bench_options.check = !bench_no_check;
      if (!bench_options.plot.empty()) {
        if (table != "table1" && table != "robots")
          throw InputError("--plot", "only bench table1 and bench robots draw a plot");
        render::check_picture_path(bench_options.plot);
      }
      if (table == "table1") return bench::run_table1(std::cout, bench_options);
      if (table == "table2") return bench::run_table2(std::cout, bench_options);
      if (table == "quality") return bench::run_quality(std::cout, bench_options);
      if (table == "robots") return bench::run_robots(std::cout, bench_options);
      return bench::run_scale(std::cout, bench_options, self_path(argv[0]));
    }
    if (*optimal) return run_optimal(optimal_input, optimal_out, exact_options);
    if (*renderc)
      return render::run_render(render_input,
                                render_at >= 0 ? std::optional<int64_t>(render_at) : std::nullopt,
                                render_out);
    if (*replayc) return render::run_replay(replay_input, replay_out);
#ifdef TERMES_WITH_DDS
    if (*worldc) return world_node::run_world(world_options);
    if (*coordc) {
      if (!coord_http.empty()) coord_options.http = dashboard::parse_http_address(coord_http);
      coord_options.order = task_order(coord_order);
      return coordinator_node::run_coordinator(coord_options);
    }
    if (*agentc) {
      for (int32_t k = 0; k < agent_options.count; ++k)
        agent_options.node.robots.push_back(agent_options.first_id + k);
      if (agent_options.node.identity.empty())
        agent_options.node.identity =
            termes::dds::agent_identity(agent_options.first_id, agent_options.count);
      return robot_agent::run_agent(agent_options, robot_agent::simulated_drivers(agent_options));
    }
    if (*launchc) {
      struct RemovedAtEnd {
        std::string path;
        ~RemovedAtEnd() {
          std::error_code ec;
          if (!path.empty()) std::filesystem::remove(path, ec);
        }
      } trimmed;
      if (launch_trim) {
        trimmed.path = write_trimmed_plan(launch_options.input, launch_tree);
        launch_options.input = trimmed.path;
        launch_tree.clear();  // the plan has its tree
      }
      if (!launch_tree.empty()) launch_options.coordinator_args = {"--tree", launch_tree};
      // The coordinator picks its task order for the team this launch starts.
      launch_options.coordinator_args.insert(
          launch_options.coordinator_args.end(),
          {"--order", launch_order, "--expect-robots", std::to_string(launch_options.robots)});
      if (!launch_schedule.empty()) {
        launch_options.coordinator_args.push_back("--schedule");
        launch_options.coordinator_args.push_back(
            std::filesystem::absolute(launch_schedule).string());
      }
      return world_node::run_launch(launch_options, self_path(argv[0]));
    }
#endif
    if (*gen) {
      const std::string text =
          format_structure(random_structure(gen_rows, gen_cols, gen_height, gen_empty, gen_seed));
      if (gen_out == "-") {
        std::cout << text;
      } else {
        std::ofstream f(gen_out);
        if (!(f << text)) throw InputError(gen_out, "cannot write");
      }
      return 0;
    }
  } catch (const InputError& e) {
    fmt::print(stderr, "termes: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "termes: error: out of memory\n");
    return kExitBadInput;
  } catch (const std::exception& e) {  // a bug of ours, never the user's input
    fmt::print(stderr, "termes: internal error: {}\n", e.what());
    return 3;
  }
  return 0;
}
