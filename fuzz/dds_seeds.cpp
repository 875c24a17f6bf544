// Writes the DDS fuzz target's seed corpus: a few real samples of every
// message type, serialized by the generated PubSubTypes, each prefixed with
// the byte naming its type. Run by hand when the messages change:
//   fuzz_dds_seeds fuzz/corpus/dds
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "DdsWire.hpp"
#include "termes/dds/Convert.hpp"

namespace {

using namespace termes;
namespace wire = termes::dds::wire;

int written = 0;

void write(const std::string& dir, const std::string& name, fuzz::WireKind kind,
           const std::vector<uint8_t>& payload) {
  if (payload.empty()) {
    std::fprintf(stderr, "dds_seeds: %s did not serialize\n", name.c_str());
    std::exit(1);
  }
  std::ofstream out(dir + "/" + name + ".bin", std::ios::binary);
  const auto tag = static_cast<char>(kind);
  out.write(&tag, 1);
  out.write(reinterpret_cast<const char*>(payload.data()),
            static_cast<std::streamsize>(payload.size()));
  if (!out) {
    std::fprintf(stderr, "dds_seeds: cannot write %s/%s.bin\n", dir.c_str(), name.c_str());
    std::exit(1);
  }
  ++written;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_dds_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const Plan& plan = fuzz::fixture_plan();
  const Grid g = plan.workspace;
  const int32_t boundary = g.index(0, 1);
  using K = fuzz::WireKind;

  write(dir, "robot-state-reservoir", K::RobotState,
        fuzz::serialize<wire::RobotState_PubSubType>(dds::to_wire(dds::RobotStatus{}, g)));
  write(dir, "robot-state-on-grid", K::RobotState,
        fuzz::serialize<wire::RobotState_PubSubType>(
            dds::to_wire(dds::RobotStatus{.robot = 3,
                                          .sequence = 7,
                                          .cell = boundary,
                                          .height = 0,
                                          .carrying = true,
                                          .health = dds::RobotHealth::Degraded,
                                          .stamp_ns = 1'700'000'000'000'000'000},
                         g)));

  const auto assignment = [&](const std::string& name, const dds::Assignment& a) {
    write(dir, name, K::Assignment,
          fuzz::serialize<wire::Assignment_PubSubType>(dds::to_wire(a, g)));
  };
  assignment("assignment-enter", {.robot = 0,
                                  .sequence = 1,
                                  .tick = 0,
                                  .action = RobotAction::Enter,
                                  .cell = boundary,
                                  .carry = true,
                                  .tick_robots = 2});
  assignment(
      "assignment-place",
      {.robot = 0, .sequence = 2, .tick = 1, .action = RobotAction::Place, .cell = g.index(1, 1)});
  assignment("assignment-exit",
             {.robot = 0, .sequence = 3, .tick = 2, .action = RobotAction::Exit});
  assignment("assignment-wait", {.robot = 1, .sequence = 1, .tick = 2});

  const auto result = [&](const std::string& name, const dds::ActionResult& r) {
    write(dir, name, K::ActionResult,
          fuzz::serialize<wire::ActionResult_PubSubType>(dds::to_wire(r, g)));
  };
  result("result-done-place", {.robot = 0,
                               .sequence = 2,
                               .status = dds::ActionStatus::Done,
                               .action = RobotAction::Place,
                               .cell = g.index(1, 1)});
  result("result-failed-exit", {.robot = 4,
                                .sequence = 9,
                                .status = dds::ActionStatus::Failed,
                                .action = RobotAction::Exit});

  // World states of the fixture's workspace, so that the coordinator part
  // of the target resumes from them: the start, a build halfway with a
  // loaded robot on the grid, and the target standing.
  dds::WorldSnapshot start;
  start.heights = plan.start();
  start.changes.assign(static_cast<size_t>(g.cells()), 0);
  start.robots = {{.robot = 0}, {.robot = 1}};
  write(dir, "world-start", K::WorldState,
        fuzz::serialize<wire::WorldState_PubSubType>(dds::to_wire(start)));

  dds::WorldSnapshot mid = start;
  const Action& first = plan.actions.front();
  mid.heights.data()[first.cell] += first.op == Op::Add ? 1 : -1;
  mid.version = 1;
  mid.last_change = dds::WorldChange{0, first.cell, first.op == Op::Add ? 1 : -1};
  mid.changes[static_cast<size_t>(first.cell)] = 1;
  mid.tick = 5;
  mid.robots = {{.robot = 0, .cell = boundary, .carrying = true, .sequence = 4}, {.robot = 1}};
  write(dir, "world-mid-build", K::WorldState,
        fuzz::serialize<wire::WorldState_PubSubType>(dds::to_wire(mid)));

  dds::WorldSnapshot done;
  done.heights = plan.target();
  done.version = static_cast<uint64_t>(plan.operations());
  const Action& last = plan.actions.back();
  done.last_change = dds::WorldChange{1, last.cell, last.op == Op::Add ? 1 : -1};
  done.tick = 40;
  done.rejected = 1;
  write(dir, "world-done", K::WorldState,
        fuzz::serialize<wire::WorldState_PubSubType>(dds::to_wire(done)));

  write(dir, "build-progress", K::BuildProgress,
        fuzz::serialize<wire::BuildProgress_PubSubType>(
            dds::to_wire(dds::BuildProgress{.coordinator = 0,
                                            .operations_done = 3,
                                            .operations_total = plan.operations(),
                                            .tick = 12,
                                            .robots_active = 2,
                                            .reassignments = 1,
                                            .finished = false})));
  write(dir, "coordinator-presence", K::CoordinatorPresence,
        fuzz::serialize<wire::CoordinatorPresence_PubSubType>(
            dds::to_wire(dds::CoordinatorPresence{.instance = 0x9e3779b97f4a7c15ULL,
                                                  .started_ns = 1765600000000000000,
                                                  .assigning = true,
                                                  .coordinator = 0,
                                                  .pid = 4242,
                                                  .host = "builder-1"})));
  std::printf("dds_seeds: wrote %d samples to %s\n", written, dir.c_str());
  return 0;
}
