// The fleet's QoS over a real Fast DDS, on loopback participants: keyed
// instances per robot, late joiners, liveliness of killed robot processes.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "dds/DdsTest.hpp"
#include "support/Matrices.hpp"
#include "termes/dds/Convert.hpp"
#include "termes/dds/Participant.hpp"

extern char** environ;

namespace termes::dds {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const Grid kGrid{8, 8};
constexpr int32_t kRobots = 40;  // > Fast DDS's default of 10 instances

wire::Assignment_ assignment(int32_t robot, uint64_t sequence) {
  Assignment a;
  a.robot = robot;
  a.sequence = sequence;
  a.tick = static_cast<int64_t>(sequence);
  a.action = RobotAction::Move;
  a.cell = kGrid.index(robot % kGrid.rows, static_cast<int32_t>(sequence) % kGrid.cols);
  return to_wire(a, kGrid);
}

/// Latest sequence number received per robot.
template <class Msg>
void collect(Reader<Msg>& reader, std::map<int32_t, uint64_t>& last, int64_t* samples = nullptr) {
  for (const auto& m : reader.take()) {
    last[m.robot_id()] = m.sequence_number();
    if (samples) ++*samples;
  }
}

TEST(DdsTransport, ParticipantTearsDownAndComesBack) {
  for (int round = 0; round < 3; ++round) {
    Participant p(test::loopback(1, "teardown"));
    auto w = p.writer<wire::Assignment_>();
    auto r = p.reader<wire::Assignment_>();
    ASSERT_TRUE(test::eventually([&] { return r.matched() == 1 && w.matched() == 1; }));
    ASSERT_TRUE(w.write(assignment(0, 1)));
    ASSERT_TRUE(r.wait(10s));
    EXPECT_EQ(r.take().size(), 1u);
  }  // each round deletes every entity; the next starts from nothing
}

TEST(DdsTransport, FortyRobotsAreFortyInstancesOfTheAssignmentTopic) {
  Participant coordinator(test::loopback(2, "coordinator"));
  Participant fleet(test::loopback(2, "fleet"));
  auto writer = coordinator.writer<wire::Assignment_>();
  auto reader = fleet.reader<wire::Assignment_>();
  ASSERT_TRUE(test::eventually([&] { return writer.matched() == 1; }));
  for (uint64_t sequence = 1; sequence <= 2; ++sequence) {
    for (int32_t robot = 0; robot < kRobots; ++robot) {
      ASSERT_TRUE(writer.write(assignment(robot, sequence))) << "robot " << robot;
    }
  }
  std::map<int32_t, uint64_t> last;
  ASSERT_TRUE(test::eventually([&] {
    collect(reader, last);
    if (last.size() != kRobots) return false;
    for (const auto& [robot, sequence] : last) {
      if (sequence != 2) return false;
    }
    return true;
  })) << "received "
      << last.size() << " of " << kRobots << " robots";
}

TEST(DdsTransport, FortyRobotStatesArriveBestEffort) {
  Participant fleet(test::loopback(3, "fleet"));
  Participant coordinator(test::loopback(3, "coordinator"));
  auto writer = fleet.writer<wire::RobotState_>();
  auto reader = coordinator.reader<wire::RobotState_>();
  ASSERT_TRUE(test::eventually([&] { return writer.matched() == 1; }));
  std::map<int32_t, uint64_t> last;
  // Robots publish state periodically; best effort may drop a sample, never a key.
  ASSERT_TRUE(test::eventually([&] {
    for (int32_t robot = 0; robot < kRobots; ++robot) {
      RobotStatus s;
      s.robot = robot;
      s.sequence = 7;
      s.cell = kGrid.index(robot / kGrid.cols % kGrid.rows, robot % kGrid.cols);
      if (!writer.write(to_wire(s, kGrid))) return false;
    }
    std::this_thread::sleep_for(50ms);
    collect(reader, last);
    return last.size() == kRobots;
  })) << "received "
      << last.size() << " of " << kRobots << " robots";
  for (const auto& [robot, sequence] : last) EXPECT_EQ(sequence, 7u) << robot;
}

TEST(DdsTransport, LateJoinerGetsTheLastSamplePerKey) {
  Participant coordinator(test::loopback(4, "coordinator"));
  auto assignments = coordinator.writer<wire::Assignment_>();
  auto worlds = coordinator.writer<wire::WorldState_>();
  auto progress = coordinator.writer<wire::BuildProgress_>();
  auto results = coordinator.writer<wire::ActionResult_>();
  for (uint64_t sequence = 1; sequence <= 3; ++sequence) {
    for (int32_t robot = 0; robot < kRobots; ++robot) {
      ASSERT_TRUE(assignments.write(assignment(robot, sequence)));
    }
  }
  WorldSnapshot world;
  world.heights = HeightMap::Zero(kGrid.rows, kGrid.cols);
  for (int32_t id : {0, 1}) {
    world.world = id;
    world.version = 0;
    world.last_change.reset();
    world.heights.setZero();
    ASSERT_TRUE(worlds.write(to_wire(world)));
    for (int32_t change = 1; change <= 5 - 3 * id; ++change) {  // world 0: 5 changes, world 1: 2
      world.version = static_cast<uint64_t>(change);
      world.heights.data()[change] += 1;
      world.last_change = WorldChange{.robot = change % kRobots, .cell = change, .delta = 1};
      ASSERT_TRUE(worlds.write(to_wire(world)));
    }
  }
  for (int64_t done = 0; done <= 10; ++done) {
    ASSERT_TRUE(
        progress.write(to_wire(BuildProgress{.operations_done = done, .operations_total = 10})));
  }
  ActionResult result;
  result.robot = 3;
  ASSERT_TRUE(results.write(to_wire(result, kGrid)));

  // Only now does anyone subscribe.
  Participant late(test::loopback(4, "late robot"));
  auto assignment_reader = late.reader<wire::Assignment_>();
  auto world_reader = late.reader<wire::WorldState_>();
  auto progress_reader = late.reader<wire::BuildProgress_>();
  auto result_reader = late.reader<wire::ActionResult_>();

  std::map<int32_t, uint64_t> last;
  int64_t samples = 0;
  std::map<int32_t, WorldSnapshot> snapshots;
  std::vector<BuildProgress> progresses;
  const auto drain = [&] {
    collect(assignment_reader, last, &samples);
    for (const auto& m : world_reader.take()) {
      auto d = from_wire(m);
      ASSERT_TRUE(d) << d.error();
      snapshots[d->world] = *d;
    }
    for (const auto& m : progress_reader.take()) progresses.push_back(*from_wire(m));
  };
  ASSERT_TRUE(test::eventually([&] {
    drain();
    return last.size() == kRobots && snapshots.size() == 2 && !progresses.empty();
  })) << last.size()
      << " robots, " << snapshots.size() << " worlds, " << progresses.size() << " progress samples";
  ASSERT_TRUE(test::eventually([&] { return result_reader.matched() == 1; }));
  std::this_thread::sleep_for(500ms);  // anything else in the writers' histories would arrive now
  drain();

  EXPECT_EQ(samples, kRobots) << "exactly one assignment per robot, the last";
  for (const auto& [robot, sequence] : last) EXPECT_EQ(sequence, 3u) << "robot " << robot;
  ASSERT_EQ(snapshots.size(), 2u);
  EXPECT_EQ(snapshots[0].version, 5u);
  EXPECT_EQ(snapshots[1].version, 2u);
  EXPECT_EQ(snapshots[1].heights, world.heights);
  ASSERT_TRUE(snapshots[0].last_change);
  EXPECT_EQ(snapshots[0].last_change->cell, 5);
  ASSERT_EQ(progresses.size(), 1u);
  EXPECT_EQ(progresses[0].operations_done, 10);
  EXPECT_TRUE(result_reader.take().empty()) << "results are volatile: a late joiner gets none";
}

TEST(DdsTransport, AWholeLargeWorldReachesALateJoiner) {
  // 1024 x 1024 heights: a 4 MiB sample, fragmented over UDP and repaired by
  // the reliable protocol.
  Participant coordinator(test::loopback(7, "coordinator"));
  auto worlds = coordinator.writer<wire::WorldState_>();
  WorldSnapshot world;
  world.version = 1;
  world.heights = HeightMap(1024, 1024);
  for (Eigen::Index i = 0; i < world.heights.size(); ++i) {
    world.heights.data()[i] = static_cast<int32_t>(i % 1001);
  }
  world.last_change = WorldChange{.robot = 0, .cell = 1, .delta = 1};
  ASSERT_TRUE(worlds.write(to_wire(world)));

  Participant late(test::loopback(7, "late dashboard"));
  auto reader = late.reader<wire::WorldState_>();
  std::vector<wire::WorldState_> got;
  ASSERT_TRUE(test::eventually([&] {
    for (auto& m : reader.take()) got.push_back(std::move(m));
    return !got.empty();
  }));
  const auto d = from_wire(got.front());
  ASSERT_TRUE(d) << d.error();
  EXPECT_EQ(d->heights, world.heights);
}

/// A termes_dds_robot process, killed at the latest when this goes out of scope.
class RobotProcess {
 public:
  RobotProcess(uint32_t domain, int32_t robot, std::chrono::milliseconds lease) {
    std::vector<std::string> args = {TERMES_DDS_ROBOT_PROCESS,      std::to_string(domain),
                                     test::test_partition(),        std::to_string(robot),
                                     std::to_string(lease.count()), "60"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~RobotProcess() { kill(); }
  RobotProcess(const RobotProcess&) = delete;
  RobotProcess& operator=(const RobotProcess&) = delete;

  bool running() const { return pid_ > 0; }
  /// SIGKILL: no goodbye on the wire, as when a robot's computer dies.
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

TEST(DdsTransport, LivelinessOfAKilledRobotIsLostWithinItsLease) {
  constexpr uint32_t kOffset = 5;
  Participant coordinator(test::loopback(kOffset, "coordinator"));
  auto reader = coordinator.reader<wire::RobotState_>();
  // A long discovery lease: only the writer's 1 s liveliness lease can tell.
  RobotProcess robot(test::test_domain(kOffset), 17, 30s);
  ASSERT_TRUE(robot.running());
  std::map<int32_t, uint64_t> last;
  ASSERT_TRUE(test::eventually([&] {
    collect(reader, last);
    return reader.liveliness().alive_count == 1 && last.count(17) == 1;
  })) << "the robot process never came alive";

  const auto killed = Clock::now();
  robot.kill();
  ASSERT_TRUE(test::eventually([&] { return reader.liveliness().alive_count == 0; }, 10s));
  const auto detected = std::chrono::duration<double>(Clock::now() - killed).count();
  std::printf("liveliness lost %.3f s after SIGKILL (lease %.1f s)\n", detected,
              std::chrono::duration<double>(kRobotLivelinessLease).count());
  EXPECT_LT(detected, 3.0) << "lease is 1 s";
  EXPECT_EQ(reader.liveliness().not_alive_count, 1);
  EXPECT_EQ(reader.matched(), 1) << "still matched: it was liveliness, not discovery, that noticed";
}

TEST(DdsTransport, AKilledParticipantIsDroppedAfterItsDiscoveryLease) {
  constexpr uint32_t kOffset = 6;
  Participant coordinator(test::loopback(kOffset, "coordinator"));
  auto reader = coordinator.reader<wire::RobotState_>();
  RobotProcess robot(test::test_domain(kOffset), 3, kParticipantLease);
  ASSERT_TRUE(robot.running());
  ASSERT_TRUE(test::eventually([&] { return reader.matched() == 1; }))
      << "the robot process was never discovered";

  const auto killed = Clock::now();
  robot.kill();
  ASSERT_TRUE(test::eventually([&] { return reader.matched() == 0; }, 10s));
  const auto dropped = std::chrono::duration<double>(Clock::now() - killed).count();
  std::printf("participant dropped %.3f s after SIGKILL (lease %.1f s)\n", dropped,
              std::chrono::duration<double>(kParticipantLease).count());
  EXPECT_LT(dropped, 3.0) << "lease is 1 s";
  EXPECT_EQ(reader.liveliness().alive_count, 0);
}

}  // namespace
}  // namespace termes::dds
