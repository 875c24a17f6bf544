// DDS Security (issue 7 part 4) over a real Fast DDS with the builtin
// PKI-DH, Access-Permissions and AES-GCM-GMAC plugins: certificates from
// deploy/security/make-certs.sh, loopback participants on domains of their
// own (offsets 50 to 54). Every "never received" below is paired with a positive control on
// the same domain and partition that must be received first, so a test
// cannot pass because nothing works at all.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "dds/DdsTest.hpp"
#include "dds/FleetProcess.hpp"
#include "termes/core/ScheduleFile.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/dds/Participant.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/sim/ScheduleChecker.hpp"

#include <fastdds/dds/publisher/qos/PublisherQos.hpp>

namespace termes::dds::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// The fleet's certificates (2 robots, one per agent) and a rogue's: the
/// same identity names, another CA.
class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (std::system("command -v openssl >/dev/null 2>&1") != 0) {
      skip_ = "openssl is not installed (deploy/install-deps.sh installs it)";
      return;
    }
    root_ = fs::temp_directory_path() / fmt::format("termes-security-{}", ::getpid());
    fs::remove_all(root_);
    fs::create_directories(root_);
    for (const char* which : {"fleet", "rogue"}) {
      const std::string cmd =
          fmt::format("bash '{}' '{}' --robots 2 --agents 2 2>'{}'", TERMES_MAKE_CERTS,
                      (root_ / which).string(), (root_ / (std::string(which) + ".log")).string());
      if (std::system(cmd.c_str()) != 0) {
        made_ = false;
        return;
      }
    }
    made_ = true;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    if (!root_.empty()) fs::remove_all(root_, ec);
  }
  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
    ASSERT_TRUE(made_) << "make-certs.sh failed; see " << root_;
  }

  /// Loopback participant options with `identity` from the fleet's (or the
  /// rogue's) folder.
  static ParticipantOptions secure(uint32_t offset, const std::string& identity,
                                   std::vector<int32_t> robots = {}, const char* which = "fleet") {
    ParticipantOptions o = loopback(offset, fmt::format("{} ({})", identity, which));
    o.security = security_files_in((root_ / which).string(), identity);
    o.robots = std::move(robots);
    return o;
  }

  static inline fs::path root_;
  static inline std::string skip_;
  static inline bool made_ = false;
};

wire::RobotState_ state(int32_t robot, uint64_t marker) {
  wire::RobotState_ s;
  s.robot_id(robot);
  s.sequence_number(marker);
  s.row(-1);
  s.col(-1);
  return s;
}

wire::Assignment_ assignment(int32_t robot, uint64_t marker) {
  wire::Assignment_ a;
  a.robot_id(robot);
  a.sequence_number(marker);
  a.action(5);  // wait
  a.row(-1);
  a.col(-1);
  a.tick(1);
  a.tick_robots(1);
  return a;
}

/// A robot-state writer in `partition`, made with the raw DDS API: what a
/// hostile process would do, past Participant's own choice of partitions.
fdds::DataWriter* raw_state_writer(Participant& p, const std::string& partition) {
  fdds::PublisherQos qos;
  qos.partition().push_back(partition.c_str());
  fdds::Publisher* publisher = p.domain_participant().create_publisher(qos);
  if (publisher == nullptr) return nullptr;
  fdds::DataWriterQos wq = writer_qos(Topic::RobotState);
  wq.data_sharing().off();
  return publisher->create_datawriter(&p.topic(Topic::RobotState), wq);
}

/// Whether any of `samples` carries `marker` as its sequence number.
template <class Msg>
bool has_marker(const std::vector<Msg>& samples, uint64_t marker) {
  for (const auto& m : samples)
    if (m.sequence_number() == marker) return true;
  return false;
}

constexpr uint64_t kGood = 11, kRogue = 666;

// 1. Neither a participant with no security nor one whose certificate (and
// permissions and governance) another CA signed can join: it reads nothing
// of the fleet's, and nothing it writes reaches the fleet, while the
// fleet's own coordinator and robot talk to each other on the same domain.
TEST_F(Security, ParticipantsWithoutAValidCertificateCannotJoin) {
  const uint32_t kOffset = 50;
  const auto start = Clock::now();
  Participant coordinator(secure(kOffset, "coordinator"));
  Participant robot(secure(kOffset, "agent-0-0", {0}));
  auto orders = coordinator.writer<wire::Assignment_>();
  auto states_in = coordinator.reader<wire::RobotState_>();
  auto orders_in = robot.reader<wire::Assignment_>();
  auto states = robot.writer<wire::RobotState_>();

  // The rogues: one with no security at all, and two with certificates,
  // permissions and governance that another CA signed (a coordinator and a
  // robot 0 of their own). Each tries what its kind would: read and write
  // orders, and write robot 0's state in robot 0's partition.
  Participant plain(loopback(kOffset, "rogue without security"));
  Participant forged_coordinator(secure(kOffset, "coordinator", {}, "rogue"));
  Participant forged_robot(secure(kOffset, "agent-0-0", {0}, "rogue"));
  struct Rogue {
    const char* what;
    std::optional<Reader<wire::Assignment_>> orders_in;
    std::optional<Writer<wire::Assignment_>> orders;
    std::optional<Writer<wire::RobotState_>> states;
    std::vector<wire::Assignment_> seen;
  };
  std::vector<Rogue> rogues(3);
  rogues[0].what = "no security";
  rogues[0].orders_in.emplace(plain.reader<wire::Assignment_>());
  rogues[0].orders.emplace(plain.writer<wire::Assignment_>());
  fdds::DataWriter* plain_states = raw_state_writer(plain, robot_partition(test_partition(), 0));
  ASSERT_NE(plain_states, nullptr);
  rogues[0].states.emplace(*plain_states);
  rogues[1].what = "another CA's coordinator";
  rogues[1].orders_in.emplace(forged_coordinator.reader<wire::Assignment_>());
  rogues[1].orders.emplace(forged_coordinator.writer<wire::Assignment_>());
  rogues[2].what = "another CA's robot 0";
  rogues[2].orders_in.emplace(forged_robot.reader<wire::Assignment_>());
  rogues[2].states.emplace(forged_robot.writer<wire::RobotState_>());

  // Positive control: the fleet's own participants authenticate, match and
  // exchange samples both ways.
  bool robot_got_order = false, coordinator_got_state = false;
  std::vector<wire::Assignment_> robot_orders;
  std::vector<wire::RobotState_> coordinator_states;
  const auto exchange = [&] {
    orders.write(assignment(0, kGood));
    states.write(state(0, kGood));
    for (Rogue& r : rogues) {
      if (r.orders) r.orders->write(assignment(0, kRogue));
      if (r.states) r.states->write(state(0, kRogue));
      for (auto& m : r.orders_in->take()) r.seen.push_back(m);
    }
    for (auto& m : orders_in.take()) robot_orders.push_back(m);
    for (auto& m : states_in.take()) coordinator_states.push_back(m);
    robot_got_order = has_marker(robot_orders, kGood);
    coordinator_got_state = has_marker(coordinator_states, kGood);
  };
  ASSERT_TRUE(eventually(
      [&] {
        exchange();
        return robot_got_order && coordinator_got_state;
      },
      20s))
      << "the secure fleet itself never talked (robot got an order: " << robot_got_order
      << ", coordinator got a state: " << coordinator_got_state << ")";
  const double joined = std::chrono::duration<double>(Clock::now() - start).count();
  // Now the rogues have had as long as the fleet needed, and get 3 s more
  // of writing and reading.
  const auto end = Clock::now() + 3s;
  while (Clock::now() < end) {
    exchange();
    std::this_thread::sleep_for(50ms);
  }
  for (Rogue& r : rogues) {
    EXPECT_FALSE(has_marker(r.seen, kGood)) << r.what << " read the fleet's orders";
    // The rogues' own DDS works: each reads the rogue orders (its own
    // participant's, or the other-CA coordinator's), so their silence
    // towards the fleet is the fleet's doing.
    EXPECT_TRUE(has_marker(r.seen, kRogue)) << r.what << " read no rogue orders either";
  }
  EXPECT_FALSE(has_marker(robot_orders, kRogue)) << "a rogue's assignment reached the robot";
  EXPECT_FALSE(has_marker(coordinator_states, kRogue)) << "a rogue's state reached the coordinator";
  EXPECT_EQ(orders_in.matched(), 1) << "the robot matched a writer other than the coordinator's";
  EXPECT_EQ(states_in.matched(), 1)
      << "the coordinator matched a state writer other than robot 0's";
  std::printf("security: the secure pair exchanged samples %.2f s after creation\n", joined);
}

// 2. A valid robot identity cannot publish another robot's state: creating
// a writer in robot 1's partition fails for robot 0's identity (access
// control, locally), and robot 1's state written on robot 0's own writer
// reaches the coordinator's reader but is dropped by the key check, while
// robot 0's own state from the same writer is delivered.
TEST_F(Security, ARobotCannotPublishAnotherRobotsState) {
  const uint32_t kOffset = 51;
  {
    Participant claims(secure(kOffset, "agent-0-0", {1}));  // robot 1's partition
    EXPECT_THROW(claims.writer<wire::RobotState_>(), DdsError);
    EXPECT_THROW(claims.writer<wire::ActionResult_>(), DdsError);
    EXPECT_EQ(raw_state_writer(claims, robot_partition(test_partition(), 1)), nullptr)
        << "access control let robot 0's identity write in robot 1's partition";
  }
  Participant coordinator(secure(kOffset, "coordinator"));
  Participant robot0(secure(kOffset, "agent-0-0", {0}));
  auto states_in = coordinator.reader<wire::RobotState_>();
  auto states = robot0.writer<wire::RobotState_>();
  std::vector<wire::RobotState_> got;
  ASSERT_TRUE(eventually(
      [&] {
        states.write(state(1, kRogue));  // another robot's key
        states.write(state(0, kGood));
        for (auto& m : states_in.take()) got.push_back(m);
        return has_marker(got, kGood) && coordinator.robot_writers()->dropped() >= 3;
      },
      20s))
      << "robot 0's own state never arrived, or robot 1's was never seen and dropped";
  for (const auto& m : got) EXPECT_EQ(m.robot_id(), 0) << "a state for robot " << m.robot_id();
  std::printf("security: %llu samples for robot 1 from robot 0's writer dropped\n",
              static_cast<unsigned long long>(coordinator.robot_writers()->dropped()));
}

// 3. A valid robot cannot publish assignments: access control refuses the
// writer; and a robot certificate paired with the coordinator's (validly
// signed) permissions is refused at creation, since the grant names
// another subject.
TEST_F(Security, ARobotCannotPublishAssignments) {
  const uint32_t kOffset = 52;
  Participant robot(secure(kOffset, "agent-0-0", {0}));
  EXPECT_THROW(robot.writer<wire::Assignment_>(), DdsError);
  EXPECT_THROW(robot.writer<wire::WorldState_>(), DdsError);
  EXPECT_NO_THROW(robot.reader<wire::Assignment_>()) << "it may read its orders";

  ParticipantOptions borrowed = secure(kOffset, "agent-0-0", {0});
  borrowed.security->permissions =
      security_files_in((root_ / "fleet").string(), "coordinator").permissions;
  EXPECT_THROW(Participant{borrowed}, DdsError)
      << "robot 0's certificate was accepted with the coordinator's permissions";
}

// Missing files are named, with exit status 2, before any DDS is made.
TEST_F(Security, AMissingFileIsNamed) {
  const fs::path out = root_ / "missing.out", err = root_ / "missing.err";
  NodeProcess world(TERMES_EXE,
                    {"world", TERMES_DATA_DIR "/column_2x2x3.txt", "--security-dir",
                     (root_ / "nowhere").string(), "--profile", "loopback", "--max-seconds", "5"},
                    out.string(), err.string());
  EXPECT_EQ(world.wait_for(20s), 2) << world.err();
  EXPECT_NE(world.err().find((root_ / "nowhere" / "ca.pem").string()), std::string::npos)
      << world.err();
  ParticipantOptions o = secure(53, "agent-1-1", {1});
  o.security->private_key = (root_ / "nowhere.pem").string();
  try {
    Participant p(o);
    ADD_FAILURE() << "a participant was made without its private key";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere.pem"), std::string::npos) << e.what();
  }
}

// 4. The secure fleet builds: termes launch --secure makes its own
// certificates, runs world, coordinator and 3 agents with them, and the
// schedule the coordinator issued passes the independent checker.
TEST_F(Security, TheSecureFleetCompletesABuild) {
  const std::string input = TERMES_DATA_DIR "/cube_3x3x3.txt";
  const Plan plan = planner::make_plan(read_structure(input));
  const fs::path schedule = root_ / "schedule.json";
  const fs::path out = root_ / "launch.out", err = root_ / "launch.err";
  const auto start = Clock::now();
  NodeProcess launch(
      TERMES_EXE,
      {"launch", input, "--robots", "3", "--agents", "3", "--time-scale", "0", "--secure",
       "--schedule", schedule.string(), "--profile", "loopback", "--domain",
       std::to_string(test_domain(54)), "--partition", test_partition(), "--max-seconds", "60"},
      out.string(), err.string());
  ASSERT_EQ(launch.wait_for(100s), 0) << launch.out() << launch.err();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_NE(launch.err().find("3 agent identities"), std::string::npos)
      << "launch --secure did not make its certificates:\n"
      << launch.err();
  EXPECT_NE(launch.out().find("target=reached"), std::string::npos) << launch.out();
  EXPECT_EQ(summary_value(launch.out(), "rejected"), "0") << launch.out();
  const Schedule s = read_schedule(schedule.string());
  const auto verdict = sim::check_schedule(s);
  EXPECT_TRUE(verdict.ok()) << verdict.message();
  EXPECT_EQ(verdict.operations, plan.operations());
  EXPECT_EQ(s.robots, 3);
  std::printf("security: the secure fleet built %s in %.1f s: %s", input.c_str(), seconds,
              launch.out().c_str());
}

}  // namespace
}  // namespace termes::dds::test
