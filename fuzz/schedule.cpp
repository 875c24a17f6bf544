// Fuzz target: the termes-schedule/1 reader (core ScheduleFile), and the
// schedule checker behind it, since whatever the reader accepts is the
// checker's to judge. A schedule that parses must be within core/Limits.hpp,
// name only its workspace's cells and robots, keep events in (tick, robot)
// order, and survive format_schedule unchanged; one the checker passes must
// end with its target, and gets a restart-safety verdict.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "FuzzCheck.hpp"
#include "termes/core/InputError.hpp"
#include "termes/core/Limits.hpp"
#include "termes/core/ScheduleFile.hpp"
#include "termes/sim/RestartSafety.hpp"
#include "termes/sim/ScheduleChecker.hpp"

namespace {

using namespace termes;

bool same_events(const Schedule& a, const Schedule& b) {
  if (a.events.size() != b.events.size()) return false;
  for (size_t i = 0; i < a.events.size(); ++i) {
    const ScheduleEvent &x = a.events[i], &y = b.events[i];
    if (x.tick != y.tick || x.robot != y.robot || x.action != y.action || x.cell != y.cell ||
        x.carry != y.carry)
      return false;
  }
  return true;
}

void check_matrix(const HeightMap& m, const Grid& g) {
  FUZZ_CHECK(m.rows() == g.rows && m.cols() == g.cols, "matrices are L x W");
  FUZZ_CHECK(m.minCoeff() >= 0 && m.maxCoeff() <= limits::kMaxHeight,
             "heights within [0, kMaxHeight]");
}

void check_invariants(const Schedule& s) {
  const Grid& g = s.workspace;
  FUZZ_CHECK(g.rows >= 1 && g.cols >= 1, "a workspace has cells");
  FUZZ_CHECK(int64_t{g.rows} * g.cols <= limits::kMaxWorkspaceCells, "kMaxWorkspaceCells");
  check_matrix(s.target, g);
  if (s.initial) check_matrix(*s.initial, g);
  FUZZ_CHECK(s.robots >= 0 && s.robots <= limits::kMaxRobots, "kMaxRobots");
  FUZZ_CHECK(s.makespan >= 0 && s.makespan <= limits::kMaxMakespan, "kMaxMakespan");
  FUZZ_CHECK(static_cast<int64_t>(s.events.size()) <= limits::kMaxScheduleEvents,
             "kMaxScheduleEvents");
  for (size_t i = 0; i < s.events.size(); ++i) {
    const ScheduleEvent& e = s.events[i];
    FUZZ_CHECK(e.tick >= 0 && e.tick < limits::kMaxMakespan, "tick in range");
    FUZZ_CHECK(e.robot >= 0 && e.robot < s.robots, "robot id in [0, robots)");
    if (e.action == RobotAction::Exit)
      FUZZ_CHECK(e.cell == -1, "an exit names no cell");
    else
      FUZZ_CHECK(e.cell >= 0 && e.cell < g.cells(), "event cell inside the workspace");
    FUZZ_CHECK(!e.carry || e.action == RobotAction::Enter, "only an enter carries");
    if (i > 0) {
      const ScheduleEvent& p = s.events[i - 1];
      FUZZ_CHECK(p.tick < e.tick || (p.tick == e.tick && p.robot < e.robot),
                 "events strictly sorted by (tick, robot)");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Schedule s;
  try {
    s = parse_schedule(text, "fuzz");
  } catch (const InputError& e) {
    FUZZ_CHECK(std::string_view(e.what()).starts_with("fuzz"), "errors name their source");
    return 0;
  }
  check_invariants(s);

  const Schedule back = parse_schedule(format_schedule(s), "fuzz-roundtrip");
  FUZZ_CHECK(back.workspace.rows == s.workspace.rows && back.workspace.cols == s.workspace.cols &&
                 back.initial == s.initial && back.target == s.target && back.robots == s.robots &&
                 back.makespan == s.makespan && same_events(back, s),
             "format_schedule then parse_schedule is the identity");

  const auto verdict = sim::check_schedule(s);
  if (verdict.ok()) {
    // Independent of the checker's replay: a legal schedule's places minus
    // its removes, cell by cell, are the target minus the start.
    const HeightMap start = s.start();
    std::vector<int64_t> net(static_cast<size_t>(s.workspace.cells()), 0);
    for (const ScheduleEvent& e : s.events) {
      if (e.action == RobotAction::Place) ++net[static_cast<size_t>(e.cell)];
      if (e.action == RobotAction::Remove) --net[static_cast<size_t>(e.cell)];
    }
    for (int32_t c = 0; c < s.workspace.cells(); ++c)
      FUZZ_CHECK(start.data()[c] + net[static_cast<size_t>(c)] == s.target.data()[c],
                 "a legal schedule builds its target");
    FUZZ_CHECK(verdict.makespan == s.makespan, "a legal schedule's makespan is its own");
    // Only a legal schedule has a restart-safety verdict: a robot it names
    // stands inside the workspace, during the schedule.
    if (const auto stranded = sim::first_stranding(s))
      FUZZ_CHECK(stranded->robot >= 0 && stranded->robot < s.robots && stranded->cell >= 0 &&
                     stranded->cell < s.workspace.cells() && stranded->tick >= 1 &&
                     stranded->tick < s.makespan,
                 "a stranding names a robot on a cell within the schedule");
  }
  return 0;
}
