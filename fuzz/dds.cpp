// Fuzz target: every DDS message, from raw bytes to what the coordinator
// does with it. The first byte picks the type, modulo 6: RobotState_,
// Assignment_, ActionResult_, WorldState_, BuildProgress_,
// CoordinatorPresence_ (the coordinator reads robot states, results, world
// states and its rivals' presence; agents read assignments, observers
// progress). The rest is the payload as it travels. It is
// deserialized by the generated PubSubType as a DataReader would, then
// converted by the validating from_wire (idl/src/Convert.cpp).
//  - Every accepted value must satisfy the limits Convert.hpp documents, and
//    to_wire must give back the very sample that was accepted.
//  - An accepted world state of the coordinator's workspace is what a
//    restarted coordinator resumes from (CoordinatorNode: Build::resume on
//    the world's heights with the robots where the world has them). The
//    target does the same with coordinator::Build, plain C++, and replays
//    every tick the build issues through sim::WorldModel, the rules the
//    world node judges by, with the robots placed and loaded as the sample
//    says: the coordinator must never move a robot illegally, and must
//    finish within the node's own give-up bound.
// What the node does with results and robot states beyond from_wire
// (matching results to outstanding assignments, the roster) lives inside
// the DDS node class and is not reachable here.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string_view>
#include <utility>
#include <vector>

#include "DdsWire.hpp"
#include "FuzzCheck.hpp"
#include "termes/coordinator/Build.hpp"
#include "termes/core/InputError.hpp"
#include "termes/core/Limits.hpp"
#include "termes/dds/Convert.hpp"
#include "termes/sim/WorldModel.hpp"

namespace {

using namespace termes;
namespace wire = termes::dds::wire;
using fuzz::deserialize;

/// Resumed builds only from worlds at most this tall: taller ones are legal
/// too, but their replanning costs seconds per input, which would starve the
/// rest of the search.
constexpr int32_t kResumeMaxHeight = 3;
/// And with at most this many robots.
constexpr size_t kResumeMaxRobots = 8;

const Grid& grid() {
  static const Grid g = fuzz::fixture_plan().workspace;
  return g;
}

bool refused_as(const std::string& error, std::string_view type) {
  return error.size() > type.size() + 2 && std::string_view(error).starts_with(type) &&
         error.compare(type.size(), 2, ": ") == 0;
}

/// Decodes `data` into `m` as a DataReader would and converts it with
/// `from_wire`. A payload that did not decode must be refused, and a
/// refusal must name the type.
template <class PubSubType, class Wire, class FromWire>
auto accept(const uint8_t* data, size_t size, Wire& m, std::string_view type, FromWire from_wire) {
  const bool decoded = deserialize<PubSubType>(data, size, m);
  auto d = from_wire(m);
  FUZZ_CHECK(decoded || !d, "a payload that did not decode is refused");
  if (!d) FUZZ_CHECK(refused_as(d.error(), type), "a refusal names the type");
  return d;
}

bool in_grid(int32_t cell) { return cell >= 0 && cell < grid().cells(); }

/// The cell an action names: inside the grid for enter, move, place and
/// remove; -1 for exit and wait.
void check_action_cell(const std::optional<RobotAction>& action, int32_t cell) {
  if (!action || *action == RobotAction::Exit)
    FUZZ_CHECK(cell == -1, "exit and wait name no cell");
  else
    FUZZ_CHECK(in_grid(cell), "an action's cell is inside the workspace");
}

void robot_state(const uint8_t* data, size_t size) {
  wire::RobotState_ m = dds::to_wire(dds::RobotStatus{.robot = 1, .sequence = 2}, grid());
  const auto d = accept<wire::RobotState_PubSubType>(
      data, size, m, "RobotState_",
      [](const wire::RobotState_& w) { return dds::from_wire(w, grid()); });
  if (!d) return;
  const dds::RobotStatus& s = *d;
  FUZZ_CHECK(s.robot >= 0 && s.robot < limits::kMaxRobots, "robot id in [0, kMaxRobots)");
  if (s.on_grid())
    FUZZ_CHECK(in_grid(s.cell) && s.height >= 0 && s.height <= limits::kMaxHeight,
               "an on-grid robot stands on a workspace cell of a legal height");
  else
    FUZZ_CHECK(s.cell == -1 && s.height == 0, "an off-grid robot is at (-1, -1) height 0");
  FUZZ_CHECK(s.stamp_ns >= 0, "stamps are not negative");
  FUZZ_CHECK(static_cast<uint8_t>(s.health) <= static_cast<uint8_t>(dds::RobotHealth::Failed),
             "health is ok, degraded or failed");
  FUZZ_CHECK(dds::to_wire(s, grid()) == m, "to_wire gives back the accepted sample");
}

void assignment(const uint8_t* data, size_t size) {
  wire::Assignment_ m = dds::to_wire(dds::Assignment{.robot = 1, .sequence = 2}, grid());
  const auto d = accept<wire::Assignment_PubSubType>(
      data, size, m, "Assignment_",
      [](const wire::Assignment_& w) { return dds::from_wire(w, grid()); });
  if (!d) return;
  const dds::Assignment& a = *d;
  FUZZ_CHECK(a.robot >= 0 && a.robot < limits::kMaxRobots, "robot id in [0, kMaxRobots)");
  FUZZ_CHECK(a.sequence >= 1, "sequence numbers start at 1");
  FUZZ_CHECK(a.tick >= 0 && a.tick <= limits::kMaxMakespan, "tick in [0, kMaxMakespan]");
  check_action_cell(a.action, a.cell);
  FUZZ_CHECK(!a.carry || a.action == RobotAction::Enter, "only an enter carries");
  FUZZ_CHECK(a.tick_robots >= 1 && a.tick_robots <= limits::kMaxRobots,
             "tick_robots in [1, kMaxRobots]");
  FUZZ_CHECK(dds::to_wire(a, grid()) == m, "to_wire gives back the accepted sample");
}

void action_result(const uint8_t* data, size_t size) {
  wire::ActionResult_ m = dds::to_wire(dds::ActionResult{.robot = 1, .sequence = 2}, grid());
  const auto d = accept<wire::ActionResult_PubSubType>(
      data, size, m, "ActionResult_",
      [](const wire::ActionResult_& w) { return dds::from_wire(w, grid()); });
  if (!d) return;
  const dds::ActionResult& r = *d;
  FUZZ_CHECK(r.robot >= 0 && r.robot < limits::kMaxRobots, "robot id in [0, kMaxRobots)");
  FUZZ_CHECK(r.sequence >= 1, "sequence numbers start at 1");
  FUZZ_CHECK(static_cast<uint8_t>(r.status) <= static_cast<uint8_t>(dds::ActionStatus::Failed),
             "status is done or failed");
  check_action_cell(r.action, r.cell);
  FUZZ_CHECK(dds::to_wire(r, grid()) == m, "to_wire gives back the accepted sample");
}

void build_progress(const uint8_t* data, size_t size) {
  wire::BuildProgress_ m = dds::to_wire(dds::BuildProgress{});
  const auto d = accept<wire::BuildProgress_PubSubType>(
      data, size, m, "BuildProgress_",
      [](const wire::BuildProgress_& w) { return dds::from_wire(w); });
  if (!d) return;
  const dds::BuildProgress& p = *d;
  FUZZ_CHECK(p.coordinator >= 0, "coordinator ids are not negative");
  FUZZ_CHECK(p.operations_total >= 0 && p.operations_total <= limits::kMaxPlanActions,
             "operations_total in [0, kMaxPlanActions]");
  FUZZ_CHECK(p.operations_done >= 0 && p.operations_done <= p.operations_total,
             "operations_done in [0, operations_total]");
  FUZZ_CHECK(p.tick >= 0 && p.tick <= limits::kMaxMakespan, "tick in [0, kMaxMakespan]");
  FUZZ_CHECK(p.robots_active >= 0 && p.robots_active <= limits::kMaxRobots,
             "robots_active in [0, kMaxRobots]");
  FUZZ_CHECK(p.reassignments >= 0, "reassignments are not negative");
  FUZZ_CHECK(dds::to_wire(p) == m, "to_wire gives back the accepted sample");
}

/// A rival's presence decides whether a coordinator may run at all, so the
/// order over presences must stay total: of two different coordinators,
/// exactly one keeps the domain.
void coordinator_presence(const uint8_t* data, size_t size) {
  wire::CoordinatorPresence_ m = dds::to_wire(dds::CoordinatorPresence{});
  const auto d = accept<wire::CoordinatorPresence_PubSubType>(
      data, size, m, "CoordinatorPresence_",
      [](const wire::CoordinatorPresence_& w) { return dds::from_wire(w); });
  if (!d) return;
  const dds::CoordinatorPresence& p = *d;
  FUZZ_CHECK(p.instance != 0, "instance ids are never 0");
  FUZZ_CHECK(p.started_ns >= 0 && p.coordinator >= 0 && p.pid >= 0,
             "start, coordinator id and pid are not negative");
  FUZZ_CHECK(p.host.size() <= dds::CoordinatorPresence::kMaxHostName, "a bounded host name");
  FUZZ_CHECK(p.host.find_first_of(std::string_view("\0\n\r", 3)) == std::string::npos,
             "no NUL or line break in the host name, which goes to the log");
  FUZZ_CHECK(dds::to_wire(p) == m, "to_wire gives back the accepted sample");
  FUZZ_CHECK(!dds::outranks(p, p), "no coordinator outranks itself");
  for (const bool assigning : {false, true}) {
    dds::CoordinatorPresence rival{.instance = p.instance == UINT64_MAX ? 1 : p.instance + 1,
                                   .started_ns = p.started_ns,
                                   .assigning = assigning};
    FUZZ_CHECK(dds::outranks(p, rival) != dds::outranks(rival, p),
               "of two coordinators exactly one keeps the domain");
  }
}

/// A restarted coordinator resuming from world state `w`, every tick judged
/// by the world's rules.
void resume_from(const dds::WorldSnapshot& w) {
  const Plan& plan = fuzz::fixture_plan();
  if (w.world != 0) return;  // the coordinator ignores other worlds
  if (w.heights.rows() != plan.workspace.rows || w.heights.cols() != plan.workspace.cols)
    return;  // another build's world: the coordinator stops with exit status 2
  if (w.heights.maxCoeff() > kResumeMaxHeight || w.robots.size() > kResumeMaxRobots) return;

  sim::WorldModel world(w.heights);
  std::vector<std::pair<int32_t, int32_t>> team;
  for (const dds::WorldRobot& r : w.robots) {
    if (r.cell != sim::WorldModel::kOffGrid)
      FUZZ_CHECK(world.place_robot(r.robot, r.cell, r.carrying),
                 "from_wire accepts only robots the world can hold");
    team.emplace_back(r.robot, r.cell == sim::WorldModel::kOffGrid ? coordinator::kNobody : r.cell);
  }
  // One more robot in the reservoir, as a robot that is alive but unknown
  // to the world would be, so that there is always someone to build.
  int32_t extra = 0;
  while (std::any_of(team.begin(), team.end(), [&](const auto& m) { return m.first == extra; }))
    ++extra;
  team.emplace_back(extra, coordinator::kNobody);
  std::sort(team.begin(), team.end());

  coordinator::Build build(plan, {});
  try {
    build.resume(w.heights, team);
  } catch (const InputError&) {
    // Heights the planner cannot resume from (say a boundary tower too tall
    // for a ramp), or a robot with no walk off the grid: run_coordinator
    // reports it and exits with status 2, having moved nothing.
    return;
  }
  // CoordinatorNode's give-up bound after a resumption.
  const int64_t give_up = build.now() + 4 * build.graph().total_plan_ticks + 1000;
  while (!build.finished()) {
    FUZZ_CHECK(build.now() <= give_up, "the resumed build finishes within the node's bound");
    const int64_t tick = build.now();
    std::vector<ScheduleEvent> events = build.step();
    std::sort(events.begin(), events.end(),
              [](const ScheduleEvent& a, const ScheduleEvent& b) { return a.robot < b.robot; });
    for (const ScheduleEvent& e : events) FUZZ_CHECK(e.tick == tick, "events are for now()");
    if (const auto v = world.apply_tick(tick, events)) {
      std::fprintf(stderr, "tick %lld robot %d: %s\n", static_cast<long long>(v->tick), v->robot,
                   v->detail.c_str());
      FUZZ_CHECK(false, "the coordinator never moves a robot illegally");
    }
  }
  FUZZ_CHECK(world.heights() == plan.target(), "a finished build leaves the target standing");
  FUZZ_CHECK(world.robots_on_grid().empty(), "a finished build leaves every robot off the grid");
}

void world_state(const uint8_t* data, size_t size) {
  dds::WorldSnapshot start;
  start.heights = fuzz::fixture_plan().start();
  wire::WorldState_ m = dds::to_wire(start);
  const auto d = accept<wire::WorldState_PubSubType>(
      data, size, m, "WorldState_", [](const wire::WorldState_& w) { return dds::from_wire(w); });
  if (!d) return;
  const dds::WorldSnapshot& w = *d;
  const Grid g = grid_of(w.heights);
  FUZZ_CHECK(w.world >= 0, "world ids are not negative");
  FUZZ_CHECK(g.rows >= 1 && g.cols >= 1 && int64_t{g.rows} * g.cols <= limits::kMaxWorkspaceCells,
             "a workspace of at most kMaxWorkspaceCells");
  FUZZ_CHECK(w.heights.minCoeff() >= 0 && w.heights.maxCoeff() <= limits::kMaxHeight,
             "heights in [0, kMaxHeight]");
  FUZZ_CHECK(w.last_change.has_value() == (w.version != 0), "a change exactly after version 0");
  if (w.last_change) {
    const dds::WorldChange& c = *w.last_change;
    FUZZ_CHECK(c.cell >= 0 && c.cell < g.cells(), "the change is on a workspace cell");
    FUZZ_CHECK(c.delta == 1 || c.delta == -1, "a change is one block");
    FUZZ_CHECK(c.delta == -1 || w.heights.data()[c.cell] >= 1, "a placed block stands");
  }
  FUZZ_CHECK(w.tick >= 0 && w.tick <= limits::kMaxMakespan, "tick in [0, kMaxMakespan]");
  FUZZ_CHECK(w.pending >= 0 && w.pending <= limits::kMaxRobots, "pending in [0, kMaxRobots]");
  FUZZ_CHECK(w.robots.size() <= static_cast<size_t>(limits::kMaxRobots), "at most kMaxRobots");
  std::vector<bool> taken(static_cast<size_t>(g.cells()), false);
  for (size_t i = 0; i < w.robots.size(); ++i) {
    const dds::WorldRobot& r = w.robots[i];
    FUZZ_CHECK(r.robot >= 0 && r.robot < limits::kMaxRobots, "robot id in [0, kMaxRobots)");
    FUZZ_CHECK(i == 0 || w.robots[i - 1].robot < r.robot, "robots by id, each once");
    if (r.cell == -1) continue;
    FUZZ_CHECK(r.cell >= 0 && r.cell < g.cells(), "a robot stands on a workspace cell");
    FUZZ_CHECK(!taken[static_cast<size_t>(r.cell)], "one robot per cell");
    taken[static_cast<size_t>(r.cell)] = true;
  }
  FUZZ_CHECK(w.changes.empty() || static_cast<int64_t>(w.changes.size()) == g.cells(),
             "change counts for every cell or none");
  FUZZ_CHECK(dds::to_wire(w) == m, "to_wire gives back the accepted sample");
  resume_from(w);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const auto kind = static_cast<fuzz::WireKind>(data[0] % fuzz::kWireKinds);
  const uint8_t* payload = data + 1;
  const size_t n = size - 1;
  switch (kind) {
    case fuzz::WireKind::RobotState: robot_state(payload, n); break;
    case fuzz::WireKind::Assignment: assignment(payload, n); break;
    case fuzz::WireKind::ActionResult: action_result(payload, n); break;
    case fuzz::WireKind::WorldState: world_state(payload, n); break;
    case fuzz::WireKind::BuildProgress: build_progress(payload, n); break;
    case fuzz::WireKind::CoordinatorPresence: coordinator_presence(payload, n); break;
  }
  return 0;
}
