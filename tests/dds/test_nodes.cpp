// One fleet node at a time, with the test playing every other part of the
// protocol over DDS: the world's rule enforcement and idempotence, and an
// agent's handling of re-deliveries, impossible actions and malformed
// samples.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "dds/DdsTest.hpp"
#include "dds/FleetProcess.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/dds/Convert.hpp"
#include "termes/dds/Participant.hpp"
#include "termes/planner/Workspace.hpp"

namespace termes::dds::test {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::vector<std::string> node_args(uint32_t offset) {
  return {"--domain",      std::to_string(test_domain(offset)),
          "--profile",     "loopback",
          "--partition",   test_partition(),
          "--max-seconds", "60"};
}

std::string scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("termes-{}-{}", name, ::getpid());
  fs::create_directories(dir);
  return (dir / name).string();
}

/// The newest world state the reader has, kept across calls.
struct WorldWatch {
  Reader<wire::WorldState_> reader;
  std::optional<WorldSnapshot> latest;
  void drain() {
    for (const auto& m : reader.take()) {
      auto d = from_wire(m);
      ASSERT_TRUE(d) << d.error();
      latest = *d;
    }
  }
  bool at_tick(int64_t tick) {
    drain();
    return latest && latest->tick >= tick;
  }
  const WorldRobot* robot(int32_t id) const {
    for (const auto& r : latest->robots)
      if (r.robot == id) return &r;
    return nullptr;
  }
};

Assignment assignment(int32_t robot, uint64_t seq, int64_t tick, std::optional<RobotAction> action,
                      int32_t cell, bool carry = false) {
  Assignment a;
  a.robot = robot;
  a.sequence = seq;
  a.tick = tick;
  a.action = action;
  a.cell = cell;
  a.carry = carry;
  return a;
}

ActionResult done(const Assignment& a) {
  return {a.robot, a.sequence, ActionStatus::Done, a.action, a.cell};
}

TEST(WorldNode, AppliesLegalTicksRejectsIllegalOnesLoudlyAndIgnoresDuplicates) {
  constexpr uint32_t kOffset = 30;
  const std::string input = std::string(TERMES_DATA_DIR) + "/four_towers.txt";
  const Grid grid = planner::compute_workspace(read_structure(input)).grid;
  std::vector<std::string> args = {"world", input};
  const auto common = node_args(kOffset);
  args.insert(args.end(), common.begin(), common.end());
  const std::string base = scratch("world-node");
  NodeProcess world(TERMES_EXE, args, base + ".out", base + ".err");
  ASSERT_TRUE(world.started());

  Participant p(loopback(kOffset, "coordinator and robot"));
  auto assignments = p.writer<wire::Assignment_>();
  auto results = p.writer<wire::ActionResult_>();
  auto states = p.writer<wire::RobotState_>();
  WorldWatch watch{p.reader<wire::WorldState_>()};
  RobotStatus robot;
  robot.robot = 5;
  const auto announce = [&] { states.write(to_wire(robot, grid)); };
  ASSERT_TRUE(eventually([&] {
    announce();
    return watch.at_tick(0);
  })) << world.err();
  ASSERT_EQ(watch.latest->heights.rows(), grid.rows);
  const auto act = [&](const Assignment& a, int copies) {
    // Again until the world has it pending: a sample written before the
    // world's reader matched this writer never reaches it (seen once in CI,
    // under ASan on a loaded machine). A copy of a pending one changes nothing.
    if (!eventually([&] {
          assignments.write(to_wire(a, grid));
          announce();
          return watch.at_tick(a.tick) && watch.latest->tick == a.tick && watch.latest->pending > 0;
        }))
      return false;
    for (int k = 0; k < copies; ++k) results.write(to_wire(done(a), grid));
    return eventually([&] {
      announce();
      return watch.at_tick(a.tick + 1);
    });
  };

  // Tick 0: robot 5 enters at (0, 0) with a block; its result arrives twice.
  ASSERT_TRUE(act(assignment(5, 1, 0, RobotAction::Enter, grid.index(0, 0), true), 2))
      << world.err();
  ASSERT_NE(watch.robot(5), nullptr);
  EXPECT_EQ(watch.robot(5)->cell, grid.index(0, 0));
  EXPECT_TRUE(watch.robot(5)->carrying);
  EXPECT_EQ(watch.robot(5)->sequence, 1u);
  EXPECT_EQ(watch.latest->rejected, 0u);

  // Tick 1: a move to a cell that is not a neighbour: refused whole, loudly.
  ASSERT_TRUE(act(assignment(5, 2, 1, RobotAction::Move, grid.index(2, 2)), 1)) << world.err();
  EXPECT_EQ(watch.latest->rejected, 1u);
  EXPECT_EQ(watch.robot(5)->cell, grid.index(0, 0)) << "nothing of a rejected tick is applied";
  EXPECT_THAT(world.err(), HasSubstr("REJECTED tick 1 robot 5: move-not-adjacent"));

  // Tick 2: a legal place; then its result again, which changes nothing.
  const Assignment place = assignment(5, 3, 2, RobotAction::Place, grid.index(0, 1));
  ASSERT_TRUE(act(place, 1)) << world.err();
  EXPECT_EQ(watch.latest->version, 1u);
  EXPECT_EQ(watch.latest->heights(0, 1), 1);
  EXPECT_EQ(watch.latest->changes[static_cast<size_t>(grid.index(0, 1))], 1u);
  results.write(to_wire(done(place), grid));
  assignments.write(to_wire(place, grid));  // and the assignment, re-delivered

  // A malformed assignment is refused on stderr; the world carries on.
  auto bad = to_wire(assignment(5, 4, 3, RobotAction::Move, 0), grid);
  bad.row(grid.rows + 7);
  assignments.write(bad);
  ASSERT_TRUE(eventually([&] { return world.err().find("refused a sample") != std::string::npos; }))
      << world.err();
  std::this_thread::sleep_for(300ms);
  watch.drain();
  EXPECT_EQ(watch.latest->version, 1u) << "a duplicate result placed a second block";
  EXPECT_EQ(watch.latest->tick, 3);

  // The robot goes away (disposed): the world takes it off the grid.
  states.dispose(to_wire(robot, grid));
  ASSERT_TRUE(eventually([&] {
    watch.drain();
    return watch.robot(5) == nullptr;
  })) << world.err();
  EXPECT_THAT(world.err(), HasSubstr("robot 5 removed from (0, 0)"));
  world.signal(SIGTERM);
  ASSERT_EQ(world.wait_for(20s), 0);
  EXPECT_THAT(world.out(), HasSubstr("world: tick=3 version=1 operations=1 rejected=1"));
}

TEST(AgentNode, AnswersARedeliveryWithoutActingTwiceAndRefusesTheImpossible) {
  constexpr uint32_t kOffset = 31;
  const Grid grid{5, 5};
  std::vector<std::string> args = {"agent", "--id", "7", "--time-scale", "0"};
  const auto common = node_args(kOffset);
  args.insert(args.end(), common.begin(), common.end());
  const std::string base = scratch("agent-node");
  NodeProcess agent(TERMES_EXE, args, base + ".out", base + ".err");
  ASSERT_TRUE(agent.started());

  Participant p(loopback(kOffset, "coordinator and world"));
  auto assignments = p.writer<wire::Assignment_>();
  auto worlds = p.writer<wire::WorldState_>();
  auto results = p.reader<wire::ActionResult_>();
  auto states = p.reader<wire::RobotState_>();
  WorldSnapshot world;
  world.heights = HeightMap::Zero(grid.rows, grid.cols);
  ASSERT_TRUE(worlds.write(to_wire(world)));

  std::map<uint64_t, std::vector<ActionResult>> answers;
  std::optional<RobotStatus> state;
  bool disposed = false;
  const auto drain = [&] {
    for (const auto& m : results.take()) {
      const auto r = from_wire(m, grid);
      ASSERT_TRUE(r) << r.error();
      answers[r->sequence].push_back(*r);
    }
    for (const auto& t : states.take_with_info()) {
      if (!t.valid()) {
        disposed |= t.info.instance_state == fdds::NOT_ALIVE_DISPOSED_INSTANCE_STATE;
        continue;
      }
      const auto s = from_wire(t.sample, grid);
      ASSERT_TRUE(s) << s.error();
      state = *s;
    }
  };
  ASSERT_TRUE(eventually([&] {
    drain();
    return state.has_value();
  })) << "robot 7 never announced itself\n"
      << agent.err();
  EXPECT_EQ(state->robot, 7);
  EXPECT_FALSE(state->on_grid());
  ASSERT_TRUE(eventually([&] { return assignments.matched() == 1; }));

  const Assignment enter = assignment(7, 1, 0, RobotAction::Enter, grid.index(0, 2));
  ASSERT_TRUE(assignments.write(to_wire(enter, grid)));
  ASSERT_TRUE(eventually([&] {
    drain();
    return answers.count(1) && state->sequence == 1;
  })) << agent.err();
  EXPECT_EQ(answers[1].front().status, ActionStatus::Done);
  EXPECT_EQ(state->cell, grid.index(0, 2));

  // The same assignment again: answered again, Done, and not executed (a
  // second enter from the grid would fail).
  ASSERT_TRUE(assignments.write(to_wire(enter, grid)));
  ASSERT_TRUE(eventually([&] {
    drain();
    return answers[1].size() >= 2;
  })) << agent.err();
  EXPECT_EQ(answers[1].back().status, ActionStatus::Done);
  EXPECT_EQ(state->cell, grid.index(0, 2));

  // A move to a cell that is not a neighbour: the robot refuses it.
  world.tick = 1;
  worlds.write(to_wire(world));
  ASSERT_TRUE(
      assignments.write(to_wire(assignment(7, 2, 1, RobotAction::Move, grid.index(3, 3)), grid)));
  ASSERT_TRUE(eventually([&] {
    drain();
    return answers.count(2) > 0;
  })) << agent.err();
  EXPECT_EQ(answers[2].front().status, ActionStatus::Failed);
  EXPECT_THAT(agent.err(), HasSubstr("refuses assignment 2"));
  ASSERT_TRUE(eventually([&] {
    drain();
    return state->sequence == 2;
  }));
  EXPECT_EQ(state->cell, grid.index(0, 2)) << "a refused move moved the robot";

  // An assignment for a tick the world has not reached: the robot takes it
  // and says so at once in its state (executing_sequence, its
  // acknowledgement), while it waits for the world's heights of that tick
  // and before any result.
  ASSERT_TRUE(
      assignments.write(to_wire(assignment(7, 3, 2, RobotAction::Move, grid.index(1, 2)), grid)));
  ASSERT_TRUE(eventually(
      [&] {
        drain();
        return state->executing == 3;
      },
      1500ms))
      << "robot 7 did not acknowledge assignment 3 while waiting for the world\n"
      << agent.err();
  EXPECT_EQ(state->sequence, 2u);
  EXPECT_EQ(answers.count(3), 0u) << "answered before the world reached its tick";
  world.tick = 2;
  worlds.write(to_wire(world));
  ASSERT_TRUE(eventually([&] {
    drain();
    return answers.count(3) && state->sequence == 3;
  })) << agent.err();
  EXPECT_EQ(answers[3].front().status, ActionStatus::Done);
  EXPECT_EQ(state->cell, grid.index(1, 2));
  EXPECT_EQ(state->executing, 0u) << "a finished assignment is still acknowledged as taken";

  // Malformed: an unknown action code. Refused on stderr, no answer.
  auto bad = to_wire(assignment(7, 4, 3, RobotAction::Move, grid.index(1, 3)), grid);
  bad.action(9);
  ASSERT_TRUE(assignments.write(bad));
  ASSERT_TRUE(eventually([&] { return agent.err().find("refused a sample") != std::string::npos; }))
      << agent.err();
  EXPECT_TRUE(agent.running());

  agent.signal(SIGTERM);
  ASSERT_EQ(agent.wait_for(20s), 0) << agent.err();
  ASSERT_TRUE(eventually([&] {
    drain();
    return disposed;
  })) << "the agent left without disposing of its robot";
  EXPECT_EQ(answers.count(4), 0u);
}

}  // namespace
}  // namespace termes::dds::test
