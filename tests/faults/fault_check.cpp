// termes_fault_check: judges a finished fault-injection run from the
// world's durable record, independently of the nodes' own summaries.
//
//   termes_fault_check INPUT STATE [--robots a,b,... --quiet FROM_MS TO_MS]
//
// INPUT is the structure the fleet built; STATE the world's --state file,
// with its journal in STATE.journal (one line per applied action,
// "tick robot sequence action row col carry wall_ms", action "drop" for a
// robot the world took off the grid). It checks that
//   - the world's heights equal the target, computed here from INPUT;
//   - the world rejected nothing and left no robot on the grid;
//   - no (robot, sequence) was applied twice;
//   - replaying the journal from the empty workspace through the world's
//     rules (sim::WorldModel) accepts every tick and ends on the saved
//     heights: every block that stands was placed once and none went
//     missing;
//   - with --quiet, none of the given robots acted between the two wall
//     times (milliseconds since the epoch).
// Prints key=value lines (for the reliability table) and exits 0 if all
// hold, 1 with the first failure otherwise, 2 if a file cannot be read.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "termes/core/InputError.hpp"
#include "termes/core/Schedule.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/sim/WorldModel.hpp"
#include "termes/world_node/WorldStateFile.hpp"

namespace {

using namespace termes;

struct Line {
  int64_t tick = 0;
  int32_t robot = 0;
  uint64_t sequence = 0;
  std::string action;
  int32_t row = -1, col = -1;
  int carry = 0;
  int64_t wall_ms = 0;
};

int fail(const std::string& why) {
  std::printf("verdict=FAILED\n");
  std::fprintf(stderr, "termes_fault_check: %s\n", why.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: termes_fault_check INPUT STATE [--robots a,b --quiet FROM_MS TO_MS]\n");
    return 2;
  }
  const std::string input = argv[1], state_path = argv[2];
  std::set<int32_t> quiet_robots;
  int64_t quiet_from = 0, quiet_to = -1;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--robots" && i + 1 < argc) {
      std::stringstream ss(argv[++i]);
      for (std::string id; std::getline(ss, id, ',');) quiet_robots.insert(std::stoi(id));
    } else if (a == "--quiet" && i + 2 < argc) {
      quiet_from = std::stoll(argv[++i]);
      quiet_to = std::stoll(argv[++i]);
    } else {
      std::fprintf(stderr, "termes_fault_check: unknown argument %s\n", a.c_str());
      return 2;
    }
  }

  HeightMap target;
  world_node::WorldStateFile state;
  try {
    target = planner::make_plan(read_structure(input)).target();
    state = world_node::load_world_state(state_path);
  } catch (const InputError& e) {
    std::fprintf(stderr, "termes_fault_check: %s\n", e.what());
    return 2;
  }
  std::ifstream jf(state_path + ".journal");
  if (!jf) {
    std::fprintf(stderr, "termes_fault_check: no journal %s.journal\n", state_path.c_str());
    return 2;
  }
  std::vector<Line> lines;
  for (std::string text; std::getline(jf, text);) {
    std::istringstream in(text);
    Line l;
    if (!(in >> l.tick >> l.robot >> l.sequence >> l.action >> l.row >> l.col >> l.carry >>
          l.wall_ms))
      return fail("malformed journal line: " + text);
    lines.push_back(l);
  }

  int64_t blocks = 0, actions = 0, drops = 0, quiet_violations = 0;
  std::set<std::pair<int32_t, uint64_t>> seen;
  int64_t duplicates = 0;
  std::set<int32_t> robots;
  sim::WorldModel model(HeightMap::Zero(target.rows(), target.cols()));
  const Grid g = model.grid();
  std::vector<ScheduleEvent> tick_events;
  int64_t tick = -1;
  int64_t last_tick = -1;
  std::string problem;
  const auto flush = [&]() {
    if (tick_events.empty()) return;
    std::sort(tick_events.begin(), tick_events.end(),
              [](const ScheduleEvent& a, const ScheduleEvent& b) { return a.robot < b.robot; });
    if (tick_events.front().tick <= last_tick && problem.empty())
      problem = "journal ticks go backwards at tick " + std::to_string(tick_events.front().tick);
    last_tick = tick_events.front().tick;
    if (const auto v = model.apply_tick(tick_events.front().tick, tick_events);
        v && problem.empty())
      problem = "the world's rules refuse journal tick " + std::to_string(v->tick) + " robot " +
                std::to_string(v->robot) + ": " + std::string(sim::rule_name(v->rule)) + ": " +
                v->detail;
    tick_events.clear();
  };
  for (const Line& l : lines) {
    if (l.action == "drop") {
      flush();
      ++drops;
      model.remove_robot(l.robot);
      continue;
    }
    const auto action = parse_action_name(l.action);
    if (!action) return fail("unknown action in the journal: " + l.action);
    if (l.tick != tick) flush();
    tick = l.tick;
    ++actions;
    robots.insert(l.robot);
    if (!seen.insert({l.robot, l.sequence}).second) ++duplicates;
    if (is_block_action(*action)) ++blocks;
    if (quiet_robots.count(l.robot) && l.wall_ms > quiet_from && l.wall_ms < quiet_to)
      ++quiet_violations;
    ScheduleEvent e;
    e.tick = l.tick;
    e.robot = l.robot;
    e.action = *action;
    e.cell = l.row < 0 ? -1 : g.index(l.row, l.col);
    e.carry = l.carry != 0;
    tick_events.push_back(e);
  }
  flush();

  std::printf("journal_actions=%lld\njournal_blocks=%lld\njournal_drops=%lld\n",
              static_cast<long long>(actions), static_cast<long long>(blocks),
              static_cast<long long>(drops));
  std::printf("journal_robots=%zu\nduplicates=%lld\nworld_rejected=%llu\nworld_version=%llu\n",
              robots.size(), static_cast<long long>(duplicates),
              static_cast<unsigned long long>(state.rejected),
              static_cast<unsigned long long>(state.version));
  if (quiet_to >= 0)
    std::printf("quiet_window_actions=%lld\n", static_cast<long long>(quiet_violations));
  const bool built = state.heights == target;
  std::printf("target_reached=%s\n", built ? "yes" : "no");

  if (!built) return fail("the world's final heights are not the target");
  if (state.rejected != 0) return fail("the world rejected " + std::to_string(state.rejected));
  for (const auto& r : state.robots)
    if (r.cell >= 0) return fail("robot " + std::to_string(r.robot) + " is left on the grid");
  if (duplicates != 0) return fail(std::to_string(duplicates) + " actions were applied twice");
  if (!problem.empty()) return fail(problem);
  if (model.heights() != state.heights)
    return fail("replaying the journal does not give the saved heights: a block lost or doubled");
  if (static_cast<uint64_t>(blocks) != state.version)
    return fail("the journal holds " + std::to_string(blocks) +
                " block actions, the world counts " + std::to_string(state.version));
  if (quiet_violations != 0)
    return fail(std::to_string(quiet_violations) + " actions by the quiet robots in the window");
  std::printf("verdict=ok\n");
  return 0;
}
