// The fleet end to end: termes world, coordinator and agent as separate
// processes on a loopback-only profile, each test on a domain of its own.
// The world's saved state is the independent witness: its heights must
// equal the target, nothing may have been rejected, and the blocks it
// applied must be the plan's. Timings are printed for the README, and only
// the 2 s failure-detection bound of issue 5 is asserted.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "dds/DdsTest.hpp"
#include "dds/FleetProcess.hpp"
#include "termes/core/ScheduleFile.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/dds/Convert.hpp"
#include "termes/dds/Node.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/Workspace.hpp"
#include "termes/sim/RestartSafety.hpp"
#include "termes/sim/ScheduleChecker.hpp"
#include "termes/sim/Simulator.hpp"
#include "termes/world_node/WorldStateFile.hpp"

namespace termes::dds::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kData = TERMES_DATA_DIR;

/// One fleet run: a scratch directory and the options every node shares.
class Fleet {
 public:
  Fleet(const std::string& name, uint32_t domain_offset, std::string input)
      : input_(std::move(input)),
        dir_(fs::temp_directory_path() / fmt::format("termes-fleet-{}-{}", name, ::getpid())),
        common_({"--domain", std::to_string(test_domain(domain_offset)), "--profile", "loopback",
                 "--partition", test_partition(), "--max-seconds", "100"}) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~Fleet() {
    processes_.clear();  // kill whatever is left
    if (!HasFailure()) fs::remove_all(dir_);
  }

  NodeProcess& start(const std::string& name, std::vector<std::string> args) {
    args.insert(args.end(), common_.begin(), common_.end());
    const std::string base = (dir_ / name).string();
    processes_.push_back(
        std::make_unique<NodeProcess>(TERMES_EXE, std::move(args), base + ".out", base + ".err"));
    EXPECT_TRUE(processes_.back()->started()) << name;
    return *processes_.back();
  }
  NodeProcess& world() { return start("world", {"world", input_, "--state", state_path()}); }
  NodeProcess& coordinator(const std::string& name = "coordinator") {
    return start(name, {"coordinator", input_});
  }
  /// A coordinator that writes the schedule it issued, once checked.
  NodeProcess& coordinator_with_schedule() {
    return start("coordinator", {"coordinator", input_, "--schedule", schedule_path()});
  }
  std::string schedule_path() const { return (dir_ / "schedule.json").string(); }
  NodeProcess& agent(int32_t id, int32_t count, double time_scale) {
    return start(fmt::format("agent{}", id),
                 {"agent", "--id", std::to_string(id), "--count", std::to_string(count),
                  "--time-scale", fmt::format("{}", time_scale)});
  }

  std::string state_path() const { return (dir_ / "world.json").string(); }
  /// The world's last saved state, if it has saved one yet.
  std::optional<world_node::WorldStateFile> state() const {
    try {
      if (fs::exists(state_path())) return world_node::load_world_state(state_path());
    } catch (const std::exception&) {
    }
    return std::nullopt;
  }
  /// Waits until the world has settled `tick` ticks.
  bool wait_for_tick(int64_t tick, std::chrono::seconds timeout = 60s) {
    return eventually(
        [&] {
          const auto s = state();
          return s && s->tick >= tick;
        },
        timeout);
  }
  static bool HasFailure() { return ::testing::Test::HasFailure(); }

 private:
  std::string input_;
  fs::path dir_;
  std::vector<std::string> common_;
  std::vector<std::unique_ptr<NodeProcess>> processes_;
};

/// What the build must end with, computed here from the input, not taken
/// from any node: the target on the workspace, and the plan's operations.
struct Expected {
  HeightMap target;
  int64_t operations;
};
Expected expected(const std::string& input) {
  const Plan plan = planner::make_plan(read_structure(input));
  return {plan.target(), plan.operations()};
}

/// Stops the world first (so its state keeps every robot it knew), then
/// checks its final state against the expectation.
void expect_built(Fleet& fleet, NodeProcess& world, const Expected& want, bool exact_operations) {
  world.signal(SIGTERM);
  ASSERT_EQ(world.wait_for(20s), 0) << world.err();
  const auto state = fleet.state();
  ASSERT_TRUE(state) << "the world saved no state";
  EXPECT_EQ(state->heights, want.target) << "the world's final heights are not the target";
  EXPECT_EQ(state->rejected, 0u) << world.err();
  if (exact_operations) {
    EXPECT_EQ(state->version, static_cast<uint64_t>(want.operations))
        << "blocks the world applied vs the plan's operations";
  }
  for (const auto& r : state->robots) EXPECT_EQ(r.cell, -1) << "robot " << r.robot << " left on";
  EXPECT_NE(world.out().find("target=reached"), std::string::npos) << world.out();
}

void print_summary(const std::string& test, const NodeProcess& coordinator) {
  const std::string out = coordinator.out();
  std::printf("%s: %s", test.c_str(), out.c_str());
  std::printf("%s: assignment round trip p50 %s ms, p99 %s ms\n", test.c_str(),
              summary_value(out, "rtt_p50_ms").c_str(), summary_value(out, "rtt_p99_ms").c_str());
}

TEST(Fleet, EightAgentProcessesBuildTheTajMahal) {
  const std::string input = kData + "/taj_mahal.txt";
  const Expected want = expected(input);
  Fleet fleet("taj", 20, input);
  NodeProcess& world = fleet.world();
  std::vector<NodeProcess*> agents;
  for (int32_t k = 0; k < 8; ++k) agents.push_back(&fleet.agent(k, 1, 0.0002));
  NodeProcess& coordinator = fleet.coordinator_with_schedule();
  ASSERT_EQ(coordinator.wait_for(100s), 0) << coordinator.err();
  print_summary("taj_mahal", coordinator);
  EXPECT_EQ(summary_value(coordinator.out(), "robots_used"), "8");
  EXPECT_EQ(summary_value(coordinator.out(), "operations"), std::to_string(want.operations));
  expect_built(fleet, world, want, true);
  // What the fleet did, as one schedule: the independent checker accepts it.
  const Schedule schedule = read_schedule(fleet.schedule_path());
  const auto verdict = sim::check_schedule(schedule);
  EXPECT_TRUE(verdict.ok()) << verdict.message();
  EXPECT_EQ(verdict.operations, want.operations);
  EXPECT_EQ(schedule.robots, 8);
  // And a restart at any of its ticks would have found every robot able
  // to walk off the grid.
  const auto stranded = sim::first_stranding(schedule);
  EXPECT_FALSE(stranded.has_value()) << "tick " << stranded->tick << " robot " << stranded->robot;
}

/// --order faster, the default: the coordinator simulates the plan with
/// the team it expects under termes sim's portfolio of policies and runs
/// the shortest. Giza's rmst plan only adds, and with 8 robots going by
/// layers wins (README, task order); the policy and makespan it logs must
/// be the ones the simulator gives here, in plain C++.
TEST(Fleet, TheCoordinatorRunsTheFasterTaskOrderForItsTeam) {
  const std::string input = kData + "/giza.txt";
  const Expected want = expected(input);
  const Plan plan = planner::make_plan(read_structure(input));
  const sim::SimResult best = sim::simulate(plan, {.robots = 8});
  ASSERT_EQ(best.order, sim::TaskOrder::Layers) << "the test needs an instance where layers win";

  Fleet fleet("order", 28, input);
  NodeProcess& world = fleet.world();
  for (int32_t k = 0; k < 2; ++k) fleet.agent(4 * k, 4, 0.0002);
  NodeProcess& coordinator =
      fleet.start("coordinator", {"coordinator", input, "--expect-robots", "8"});
  ASSERT_EQ(coordinator.wait_for(100s), 0) << coordinator.err();
  EXPECT_NE(coordinator.err().find(fmt::format(
                "task order layers with {} candidate tasks (the shortest simulated with 8 "
                "robots: {} ticks)",
                best.candidates, best.schedule.makespan)),
            std::string::npos)
      << coordinator.err();
  EXPECT_EQ(summary_value(coordinator.out(), "candidates"), std::to_string(best.candidates));
  EXPECT_EQ(summary_value(coordinator.out(), "order"), "layers");
  EXPECT_EQ(summary_value(coordinator.out(), "operations"), std::to_string(want.operations));
  expect_built(fleet, world, want, true);
}

/// The wall-clock second at which the coordinator logged robot `robot` lost.
std::optional<double> lost_at(const std::string& log, int32_t robot) {
  const std::regex re(fmt::format("robot {} lost \\(([a-z ]+)\\) at wall ([0-9.]+)", robot));
  std::smatch m;
  if (!std::regex_search(log, m, re)) return std::nullopt;
  return std::stod(m[2]);
}

TEST(Fleet, AKilledAgentsWorkGoesToTheOthers) {
  const std::string input = kData + "/taj_mahal.txt";
  const Expected want = expected(input);
  Fleet fleet("kill-agent", 21, input);
  NodeProcess& world = fleet.world();
  std::vector<NodeProcess*> agents;
  for (int32_t k = 0; k < 8; ++k) agents.push_back(&fleet.agent(k, 1, 0.0005));
  NodeProcess& coordinator = fleet.coordinator();
  ASSERT_TRUE(fleet.wait_for_tick(120)) << coordinator.err();
  const double killed = wall_seconds();
  agents[3]->signal(SIGKILL);  // no goodbye on the wire
  ASSERT_EQ(coordinator.wait_for(100s), 0) << coordinator.err();
  print_summary("robot_failure", coordinator);
  const auto detected = lost_at(coordinator.err(), 3);
  ASSERT_TRUE(detected) << coordinator.err();
  std::printf("robot_failure: the coordinator noticed the killed robot %.3f s after SIGKILL\n",
              *detected - killed);
  EXPECT_LT(*detected - killed, 2.0) << "issue 5: within 2 s";
  EXPECT_EQ(summary_value(coordinator.out(), "robots_lost"), "1");
  // Its unfinished work was planned again, so the total may differ from
  // the plan's; what stands must still be exactly the target.
  expect_built(fleet, world, want, false);
}

TEST(Fleet, ARestartedCoordinatorRedoesNothing) {
  const std::string input = kData + "/taj_mahal.txt";
  const Expected want = expected(input);
  Fleet fleet("restart", 22, input);
  NodeProcess& world = fleet.world();
  for (int32_t k = 0; k < 2; ++k) fleet.agent(4 * k, 4, 0.0005);
  NodeProcess& first = fleet.coordinator("coordinator1");
  ASSERT_TRUE(fleet.wait_for_tick(150)) << first.err();
  first.signal(SIGKILL);
  ASSERT_TRUE(first.wait_for(10s));
  const auto at_kill = fleet.state();
  ASSERT_TRUE(at_kill);
  NodeProcess& second = fleet.coordinator("coordinator2");
  ASSERT_EQ(second.wait_for(100s), 0) << second.err() << "world:\n" << world.err();
  print_summary("coordinator_restart", second);
  EXPECT_NE(second.err().find("resuming at world tick"), std::string::npos) << second.err();
  EXPECT_NE(second.err().find("actions are done"), std::string::npos)
      << "the restart should go on with the plan's own remaining actions\n"
      << second.err();
  expect_built(fleet, world, want, true);  // nothing redone, nothing lost
}

/// An environment variable for the processes started while it lives (they
/// copy the environment when spawned).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnv() { ::unsetenv(name_); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
};

// The race behind a CI failure of ARestartedCoordinatorRedoesNothing (the
// restarted coordinator exited 3: the world rejected a tick). A SIGKILL
// between two writes of a tick; the last assignment written reached the
// robot's agent and not the world, which settled the tick without it once
// the coordinator was gone. The robot had acted, so its own account of
// where it stood was not the world's, and the restarted coordinator plans
// from the world's: the robot refused every later assignment ("exit from an
// interior cell"), and the world rejected the tick in which another robot
// moved into the cell the world had it on. Both halves are test hooks that
// make it happen every run: TERMES_TEST_DIE_MID_TICK (the coordinator
// SIGKILLs itself before the last assignment of a tick) and
// TERMES_TEST_LOSE_DYING_ASSIGNMENT (the world forgets the last one it got
// from the dead coordinator).
TEST(Fleet, ARobotWhoseLastActionTheWorldNeverSawGoesOnFromTheWorld) {
  const std::string input = kData + "/taj_mahal.txt";
  const Expected want = expected(input);
  Fleet fleet("die-mid-tick", 27, input);
  NodeProcess* world = nullptr;
  {
    const ScopedEnv lose("TERMES_TEST_LOSE_DYING_ASSIGNMENT", "1");
    world = &fleet.world();
  }
  std::vector<NodeProcess*> agents;
  for (int32_t k = 0; k < 2; ++k) agents.push_back(&fleet.agent(4 * k, 4, 0.0005));
  NodeProcess* first = nullptr;
  {
    const ScopedEnv die("TERMES_TEST_DIE_MID_TICK", "150");
    first = &fleet.coordinator("coordinator1");
  }
  ASSERT_EQ(first->wait_for(100s), 128 + SIGKILL) << first->err();
  NodeProcess& second = fleet.coordinator("coordinator2");
  ASSERT_EQ(second.wait_for(100s), 0) << second.err() << "world:\n" << world->err();
  print_summary("die_mid_tick", second);
  // The world did settle a tick without the robot's last action.
  std::smatch m;
  const std::string world_log = world->err();
  ASSERT_TRUE(std::regex_search(world_log, m, std::regex("forgetting robot ([0-9]+)'s assignment")))
      << world_log;
  const int32_t robot = std::stoi(m[1]);
  const std::string agent_log = agents[static_cast<size_t>(robot / 4)]->err();
  std::printf("die_mid_tick: robot %d's action was not applied; its agent says: %s\n", robot,
              agent_log.find(fmt::format("robot {}: the world has", robot)) != std::string::npos
                  ? "it went on from the world's account"
                  : "nothing (the action left the robot where it was)");
  EXPECT_EQ(agent_log.find("refuses assignment"), std::string::npos) << agent_log;
  expect_built(fleet, *world, want, true);  // nothing redone, nothing lost
}

TEST(Fleet, AnAssignmentADyingCoordinatorSentOnlyToTheWorldIsNotWaitedFor) {
  // The reverse of the test above: the coordinator dies mid-tick, and its
  // robots never got the assignments of that tick that the world did
  // (TERMES_TEST_DROP_TICKS). Nobody sends them again, and the next
  // coordinator waits for the world to settle the tick; the world used to
  // wait for those results forever. Now it settles the tick without them.
  const std::string input = kData + "/taj_mahal.txt";
  const Expected want = expected(input);
  Fleet fleet("never-took", 29, input);
  NodeProcess& world = fleet.world();
  std::vector<NodeProcess*> agents;
  {
    const ScopedEnv drop("TERMES_TEST_DROP_TICKS", "150");
    for (int32_t k = 0; k < 2; ++k) agents.push_back(&fleet.agent(4 * k, 4, 0.0005));
  }
  NodeProcess* first = nullptr;
  {
    const ScopedEnv die("TERMES_TEST_DIE_MID_TICK", "150");
    first = &fleet.coordinator("coordinator1");
  }
  ASSERT_EQ(first->wait_for(100s), 128 + SIGKILL) << first->err();
  const std::string dying = first->err();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dying, m,
                                std::regex("dying after [0-9]+ of the [0-9]+ "
                                           "assignments of tick ([0-9]+)")))
      << dying;
  const int64_t tick = std::stoll(m[1]);
  ASSERT_LT(tick, 154) << "the coordinator died after the ticks the agents drop";
  NodeProcess& second = fleet.coordinator("coordinator2");
  ASSERT_EQ(second.wait_for(100s), 0) << second.err() << "world:\n" << world.err();
  print_summary("never_took", second);
  const std::string world_log = world.err();
  EXPECT_TRUE(std::regex_search(
      world_log, std::regex(fmt::format("tick {}: robot [0-9]+ never took assignment", tick))))
      << world_log;
  expect_built(fleet, world, want, true);  // nothing redone, nothing lost
}

TEST(Fleet, LaunchTrimPlansOnceForWorldAndCoordinator) {
  // termes launch --trim plans the structure once on its trimmed workspace
  // and gives that plan file to both world and coordinator, so they agree
  // on where the boundary is.
  const std::string input = kData + "/taj_mahal.txt";
  const Plan trimmed = planner::make_plan(read_structure(input), {.trim = true});
  ASSERT_LT(trimmed.workspace.cells(), planner::compute_workspace(read_structure(input)).cells());
  const fs::path dir = fs::temp_directory_path() / fmt::format("termes-launch-trim-{}", ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path schedule = dir / "schedule.json";
  NodeProcess launch(
      TERMES_EXE,
      {"launch", input, "--trim", "--robots", "4", "--agents", "1", "--time-scale", "0",
       "--schedule", schedule.string(), "--profile", "loopback", "--domain",
       std::to_string(test_domain(19)), "--partition", test_partition(), "--max-seconds", "60"},
      (dir / "launch.out").string(), (dir / "launch.err").string());
  ASSERT_EQ(launch.wait_for(100s), 0) << launch.out() << launch.err();
  EXPECT_NE(launch.out().find("target=reached"), std::string::npos) << launch.out();
  EXPECT_EQ(summary_value(launch.out(), "rejected"), "0") << launch.out();
  const Schedule s = read_schedule(schedule.string());
  EXPECT_EQ(s.workspace.rows, trimmed.workspace.rows);
  EXPECT_EQ(s.workspace.cols, trimmed.workspace.cols);
  const auto verdict = sim::check_schedule(s);
  EXPECT_TRUE(verdict.ok()) << verdict.message();
  EXPECT_EQ(verdict.operations, trimmed.operations());
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(Fleet, LateAgentsGetWork) {
  const std::string input = kData + "/stepped_pyramid.txt";
  const Expected want = expected(input);
  Fleet fleet("late", 23, input);
  NodeProcess& world = fleet.world();
  NodeProcess& coordinator = fleet.coordinator();
  // The coordinator is up, with no robots at all, before the first agent.
  ASSERT_TRUE(eventually([&] { return fleet.state().has_value(); }, 30s));
  std::this_thread::sleep_for(1s);
  ASSERT_TRUE(coordinator.running()) << coordinator.err();
  fleet.agent(0, 2, 0.002);
  ASSERT_TRUE(fleet.wait_for_tick(15)) << coordinator.err();
  fleet.agent(2, 2, 0.002);  // mid-build
  ASSERT_EQ(coordinator.wait_for(100s), 0) << coordinator.err();
  print_summary("late_join", coordinator);
  const std::regex joined("robot 2 joins at tick ([0-9]+)");
  std::smatch m;
  const std::string log = coordinator.err();
  ASSERT_TRUE(std::regex_search(log, m, joined)) << log;
  EXPECT_GE(std::stoll(m[1]), 15) << "robot 2 joined mid-build";
  expect_built(fleet, world, want, true);
  const auto state = fleet.state();
  ASSERT_TRUE(state);
  for (int32_t id = 0; id < 4; ++id) {
    const auto it = std::find_if(state->robots.begin(), state->robots.end(),
                                 [&](const WorldRobot& r) { return r.robot == id; });
    ASSERT_NE(it, state->robots.end()) << "robot " << id << " never acted";
    EXPECT_GT(it->sequence, 0u) << "robot " << id << " got no work";
  }
}

/// Every writer of assignments on a fleet's domain and partition, by GUID,
/// as a peer sees them: a second coordinator that published even one
/// assignment (transient local, reliable) shows up here.
class AssignmentWriters {
 public:
  explicit AssignmentWriters(uint32_t offset)
      : participant_(loopback(offset, "assignment watcher")),
        reader_(participant_.reader<wire::Assignment_>()) {}
  size_t count() {
    for (const auto& t : reader_.take_with_info())
      if (t.valid()) writers_.insert(writer_key(t.info.publication_handle));
    return writers_.size();
  }

 private:
  Participant participant_;
  Reader<wire::Assignment_> reader_;
  std::set<WriterKey> writers_;
};

// One coordinator per domain: a second one started while the first
// builds sees its presence and refuses to run (exit status 2, a clear
// message) before it publishes anything; and one started the moment the
// first is killed is not taken in by the dead one (its presence died with
// it), so it resumes the build.
TEST(Fleet, ASecondCoordinatorRefusesToRunAndARestartedOneDoesNot) {
  const std::string input = kData + "/taj_mahal.txt";
  const Expected want = expected(input);
  Fleet fleet("two-coordinators", 25, input);
  AssignmentWriters writers(25);
  NodeProcess& world = fleet.world();
  for (int32_t k = 0; k < 2; ++k) fleet.agent(4 * k, 4, 0.0005);
  NodeProcess& first = fleet.coordinator("coordinator1");
  ASSERT_TRUE(fleet.wait_for_tick(60)) << first.err();

  const auto started = std::chrono::steady_clock::now();
  NodeProcess& second = fleet.coordinator("coordinator2");
  ASSERT_EQ(second.wait_for(20s), 2) << second.err();
  std::printf("second_coordinator: refused after %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  EXPECT_NE(second.err().find("another coordinator is running on domain"), std::string::npos)
      << second.err();
  EXPECT_NE(second.err().find("and assigning); two would hand the same robots conflicting"),
            std::string::npos)
      << second.err();
  EXPECT_EQ(second.out(), "") << "a refusing coordinator prints no summary";
  EXPECT_TRUE(first.running()) << first.err();
  // (The first says the second must refuse only if the second's presence
  // reached it before the second left: not asserted.)
  ASSERT_TRUE(eventually([&] { return writers.count() >= 1; }));
  EXPECT_EQ(writers.count(), 1u) << "the second coordinator published assignments";

  // Killed mid-build and replaced at once, well inside the 1 s discovery
  // lease: the replacement must not take the dead one for a rival.
  ASSERT_TRUE(fleet.wait_for_tick(150)) << first.err();
  first.signal(SIGKILL);
  ASSERT_TRUE(first.wait_for(10s));
  NodeProcess& third = fleet.coordinator("coordinator3");
  ASSERT_EQ(third.wait_for(100s), 0) << third.err();
  EXPECT_EQ(third.err().find("another coordinator"), std::string::npos) << third.err();
  EXPECT_NE(third.err().find("resuming at world tick"), std::string::npos) << third.err();
  EXPECT_EQ(writers.count(), 2u) << "the first and the third coordinator, no other";
  expect_built(fleet, world, want, true);
}

// Two coordinators started together: exactly one refuses, before either
// publishes an assignment, and the other builds.
TEST(Fleet, OfTwoCoordinatorsStartedTogetherExactlyOneRuns) {
  const std::string input = kData + "/stepped_pyramid.txt";
  const Expected want = expected(input);
  Fleet fleet("twin-coordinators", 26, input);
  AssignmentWriters writers(26);
  NodeProcess& world = fleet.world();
  fleet.agent(0, 2, 0.002);
  NodeProcess& a = fleet.coordinator("coordinator_a");
  NodeProcess& b = fleet.coordinator("coordinator_b");
  ASSERT_TRUE(eventually([&] { return !a.running() || !b.running(); }, 30s)) << a.err() << b.err();
  const bool a_refused = !a.running();
  NodeProcess& loser = a_refused ? a : b;
  NodeProcess& winner = a_refused ? b : a;
  ASSERT_EQ(loser.wait_for(1s), 2) << loser.err();
  EXPECT_NE(loser.err().find("another coordinator is running on domain"), std::string::npos)
      << loser.err();
  ASSERT_EQ(winner.wait_for(100s), 0) << winner.err();
  EXPECT_EQ(writers.count(), 1u) << "both coordinators published assignments";
  EXPECT_EQ(summary_value(winner.out(), "operations"), std::to_string(want.operations));
  expect_built(fleet, world, want, true);
}

/// A type support that puts whatever bytes it is given on the wire under a
/// fleet type's name: a peer with a broken or hostile serializer.
class RawBytesType : public fdds::TopicDataType {
 public:
  explicit RawBytesType(std::string_view name) {
    setName(std::string(name).c_str());
    m_typeSize = 256;
    m_isGetKeyDefined = true;  // the fleet's topics are keyed
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& bytes = *static_cast<std::vector<uint8_t>*>(data);
    if (bytes.size() > payload->max_size) return false;
    std::copy(bytes.begin(), bytes.end(), payload->data);
    payload->length = static_cast<uint32_t>(bytes.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return
        [data] { return static_cast<uint32_t>(static_cast<std::vector<uint8_t>*>(data)->size()); };
  }
  void* createData() override { return new std::vector<uint8_t>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<uint8_t>*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool) override {
    handle->value[0] = 0xee;  // one instance for every junk sample
    return true;
  }
};

/// A DomainParticipant on the fleet's domain and partition that writes raw
/// bytes on `topic`.
class JunkWriter {
 public:
  JunkWriter(uint32_t offset, Topic topic) {
    const ParticipantOptions options = loopback(offset, "junk");
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        options.domain_id, participant_qos(options));
    EXPECT_NE(participant_, nullptr);
    fdds::TypeSupport type(new RawBytesType(type_name(topic)));
    EXPECT_EQ(type.register_type(participant_), ReturnCode::RETCODE_OK);
    auto* t = participant_->create_topic(std::string(topic_name(topic)),
                                         std::string(type_name(topic)), fdds::TOPIC_QOS_DEFAULT);
    fdds::PublisherQos pub;
    pub.partition().push_back(options.partition.c_str());
    auto* publisher = participant_->create_publisher(pub);
    fdds::DataWriterQos qos = writer_qos(topic);
    qos.data_sharing().off();
    writer_ = publisher->create_datawriter(t, qos);
    EXPECT_NE(writer_, nullptr);
  }
  ~JunkWriter() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  bool write(std::vector<uint8_t> bytes) { return writer_->write(&bytes); }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
};

// Issue 7: a malformed or hostile sample must never crash the coordinator,
// nor move a robot. While a fleet builds, a peer sends undecodable payloads
// (a bad encapsulation header, which the generated deserialize throws on,
// and a truncated one), a result answering an assignment never sent, and a
// robot state with a sequence number that would wrap. The coordinator
// refuses and counts them all, and the build is exactly the plan's.
TEST(Fleet, HostileSamplesAreRefusedAndTheBuildGoesOn) {
  const std::string input = kData + "/stepped_pyramid.txt";
  const Expected want = expected(input);
  Fleet fleet("hostile", 24, input);
  NodeProcess& world = fleet.world();
  fleet.agent(0, 2, 0.002);
  NodeProcess& coordinator = fleet.coordinator_with_schedule();
  JunkWriter junk_results(24, Topic::ActionResult), junk_states(24, Topic::RobotState);
  Participant peer(loopback(24, "hostile peer"));
  Writer<wire::ActionResult_> results = peer.writer<wire::ActionResult_>();
  Writer<wire::RobotState_> states = peer.writer<wire::RobotState_>();
  const Grid grid = planner::compute_workspace(read_structure(input)).grid;
  ActionResult never_sent;
  never_sent.robot = 7;  // no robot of the fleet: its own samples stay untouched
  never_sent.sequence = 999999;
  RobotStatus wrapping;
  wrapping.robot = 7;
  wrapping.sequence = UINT64_MAX;
  // Acknowledges an assignment at or below the last it executed. Another
  // robot than `wrapping`'s: RobotState keeps one sample per robot, so on a
  // loaded machine the second of two back to back replaced the first
  // before the coordinator read it.
  RobotStatus bad_ack;
  bad_ack.robot = 6;
  bad_ack.sequence = 5;
  bad_ack.executing = 5;
  // A repeat of robot 0's first answer, long after: late, not hostile. It
  // is counted (late_results) and not refused.
  ActionResult late;
  late.robot = 0;
  late.sequence = 1;
  bool late_sent = false;
  int32_t rounds = 0;
  while (coordinator.running() && rounds < 2000) {
    if (!late_sent) {
      const auto s = fleet.state();
      if (s && s->tick > 20) {
        results.write(to_wire(late, grid));
        late_sent = true;
      }
    }
    junk_results.write({0x00, 0x01, 0x01, 0x00, 0x00});  // bad encapsulation
    junk_states.write({0x00, 0x01, 0x00, 0x00, 0x07});   // CDR header, no fields
    results.write(to_wire(never_sent, grid));
    states.write(to_wire(wrapping, grid));
    states.write(to_wire(bad_ack, grid));
    ++rounds;
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_EQ(coordinator.wait_for(100s), 0) << coordinator.err();
  ASSERT_GT(rounds, 5) << "the build ended before the junk could reach it";
  print_summary("hostile_samples", coordinator);
  const std::string out = coordinator.out(), err = coordinator.err();
  EXPECT_GT(std::stoll(summary_value(out, "undecodable_samples")), 0) << err;
  EXPECT_GT(std::stoll(summary_value(out, "refused_samples")), 0) << err;
  EXPECT_NE(err.find("answers sequence 999999, which is not the assignment"), std::string::npos)
      << err;
  ASSERT_TRUE(late_sent) << "the build ended before tick 20";
  EXPECT_GT(std::stoll(summary_value(out, "late_results")), 0) << err;
  EXPECT_EQ(err.find("robot 0 answers sequence 1,"), std::string::npos) << err;
  EXPECT_NE(err.find("sequence_number 18446744073709551615 is above the limit"), std::string::npos)
      << err;
  EXPECT_NE(err.find("executing_sequence 5 is not above sequence_number 5"), std::string::npos)
      << err;
  EXPECT_EQ(summary_value(out, "operations"), std::to_string(want.operations));
  expect_built(fleet, world, want, true);
  const auto verdict = sim::check_schedule(read_schedule(fleet.schedule_path()));
  EXPECT_TRUE(verdict.ok()) << verdict.message();
}

}  // namespace
}  // namespace termes::dds::test
