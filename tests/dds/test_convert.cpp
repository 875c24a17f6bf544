// One conversion pair per message: round trips, and a refusal with a
// message for every kind of malformed sample a peer could send.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/Matrices.hpp"
#include "termes/core/Limits.hpp"
#include "termes/dds/Convert.hpp"
#include "termes/dds/GuardedType.hpp"

namespace termes::dds {
namespace {

using ::testing::HasSubstr;

const Grid kGrid{5, 7};

template <class T>
void expect_refused(const Decoded<T>& d, const std::string& fragment) {
  ASSERT_FALSE(d.ok()) << "accepted a sample that should be refused for: " << fragment;
  EXPECT_THAT(d.error(), HasSubstr(fragment));
}

// ---- round trips ----

TEST(DdsConvert, RobotStateRoundTripOnGridAndOff) {
  RobotStatus on;
  on.robot = 41;
  on.sequence = 17;
  on.cell = kGrid.index(3, 6);
  on.height = 4;
  on.carrying = true;
  on.health = RobotHealth::Degraded;
  on.stamp_ns = 1'700'000'000'123'456'789;
  on.executing = 18;
  const auto wire_on = to_wire(on, kGrid);
  EXPECT_EQ(wire_on.executing_sequence(), 18u);
  EXPECT_TRUE(wire_on.on_grid());
  EXPECT_EQ(wire_on.row(), 3);
  EXPECT_EQ(wire_on.col(), 6);
  const auto back = from_wire(wire_on, kGrid);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->robot, 41);
  EXPECT_EQ(back->sequence, 17u);
  EXPECT_EQ(back->cell, on.cell);
  EXPECT_EQ(back->height, 4);
  EXPECT_TRUE(back->carrying);
  EXPECT_EQ(back->health, RobotHealth::Degraded);
  EXPECT_EQ(back->stamp_ns, on.stamp_ns);
  EXPECT_EQ(back->executing, 18u);

  RobotStatus off;
  off.robot = 0;
  off.health = RobotHealth::Failed;
  const auto wire_off = to_wire(off, kGrid);
  EXPECT_FALSE(wire_off.on_grid());
  EXPECT_EQ(wire_off.row(), -1);
  EXPECT_EQ(wire_off.col(), -1);
  const auto back_off = from_wire(wire_off, kGrid);
  ASSERT_TRUE(back_off) << back_off.error();
  EXPECT_FALSE(back_off->on_grid());
  EXPECT_EQ(back_off->health, RobotHealth::Failed);
}

TEST(DdsConvert, AssignmentRoundTripEveryAction) {
  const std::optional<RobotAction> actions[] = {RobotAction::Enter, RobotAction::Move,
                                                RobotAction::Place, RobotAction::Remove,
                                                RobotAction::Exit,  std::nullopt};
  uint64_t sequence = 1;
  for (const auto& action : actions) {
    Assignment a;
    a.robot = 65535;
    a.sequence = sequence++;
    a.tick = limits::kMaxMakespan;
    a.action = action;
    const bool takes_cell = action && *action != RobotAction::Exit;
    a.cell = takes_cell ? kGrid.index(0, 2) : -1;
    a.carry = action == RobotAction::Enter;
    const auto back = from_wire(to_wire(a, kGrid), kGrid);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->robot, a.robot);
    EXPECT_EQ(back->sequence, a.sequence);
    EXPECT_EQ(back->tick, a.tick);
    EXPECT_EQ(back->action, a.action);
    EXPECT_EQ(back->cell, a.cell);
    EXPECT_EQ(back->carry, a.carry);
  }
  EXPECT_EQ(to_wire(Assignment{.action = std::nullopt}, kGrid).action(),
            msg::dds_::Assignment_Constants::ACTION_WAIT);
}

TEST(DdsConvert, AssignmentOfScheduleEvent) {
  const ScheduleEvent e{
      .tick = 12, .robot = 3, .action = RobotAction::Enter, .cell = 5, .carry = true};
  const Assignment a = Assignment::of(e, 9);
  EXPECT_EQ(a.robot, 3);
  EXPECT_EQ(a.sequence, 9u);
  EXPECT_EQ(a.tick, 12);
  EXPECT_EQ(a.action, RobotAction::Enter);
  EXPECT_EQ(a.cell, 5);
  EXPECT_TRUE(a.carry);
  const auto back = from_wire(to_wire(a, kGrid), kGrid);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->cell, 5);
}

TEST(DdsConvert, ActionResultRoundTrip) {
  ActionResult r;
  r.robot = 12;
  r.sequence = 99;
  r.status = ActionStatus::Failed;
  r.action = RobotAction::Place;
  r.cell = kGrid.index(4, 0);
  const auto back = from_wire(to_wire(r, kGrid), kGrid);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->robot, 12);
  EXPECT_EQ(back->sequence, 99u);
  EXPECT_EQ(back->status, ActionStatus::Failed);
  EXPECT_EQ(back->action, RobotAction::Place);
  EXPECT_EQ(back->cell, r.cell);
}

TEST(DdsConvert, WorldStateRoundTripWithAndWithoutChange) {
  WorldSnapshot start;
  start.world = 0;
  start.heights = termes::test::matrix({{0, 1, 2}, {3, 4, 5}});
  const auto wire_start = to_wire(start);
  EXPECT_EQ(wire_start.rows(), 2);
  EXPECT_EQ(wire_start.cols(), 3);
  EXPECT_EQ(wire_start.heights(), (std::vector<int32_t>{0, 1, 2, 3, 4, 5}));  // row-major
  EXPECT_EQ(wire_start.change_robot_id(), -1);
  const auto back_start = from_wire(wire_start);
  ASSERT_TRUE(back_start) << back_start.error();
  EXPECT_EQ(back_start->heights, start.heights);
  EXPECT_FALSE(back_start->last_change);

  WorldSnapshot later = start;
  later.world = 7;
  later.version = 12;
  later.heights(1, 2) = 6;
  later.last_change = WorldChange{.robot = 4, .cell = 5, .delta = 1};
  const auto back = from_wire(to_wire(later));
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->world, 7);
  EXPECT_EQ(back->version, 12u);
  EXPECT_EQ(back->heights, later.heights);
  ASSERT_TRUE(back->last_change);
  EXPECT_EQ(back->last_change->robot, 4);
  EXPECT_EQ(back->last_change->cell, 5);
  EXPECT_EQ(back->last_change->delta, 1);
}

TEST(DdsConvert, BuildProgressRoundTrip) {
  const BuildProgress p{.coordinator = 2,
                        .operations_done = 389,
                        .operations_total = 389,
                        .tick = 4096,
                        .robots_active = 40,
                        .reassignments = 3,
                        .finished = true};
  const auto back = from_wire(to_wire(p));
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->coordinator, 2);
  EXPECT_EQ(back->operations_done, 389);
  EXPECT_EQ(back->operations_total, 389);
  EXPECT_EQ(back->tick, 4096);
  EXPECT_EQ(back->robots_active, 40);
  EXPECT_EQ(back->reassignments, 3);
  EXPECT_TRUE(back->finished);
}

// ---- refusals ----

msg::dds_::RobotState_ good_state() {
  RobotStatus s;
  s.robot = 1;
  s.cell = kGrid.index(1, 1);
  s.height = 1;
  return to_wire(s, kGrid);
}

TEST(DdsConvert, RobotStateRefusesBadRobotIds) {
  auto m = good_state();
  m.robot_id(-1);
  expect_refused(from_wire(m, kGrid), "RobotState_: robot_id -1 is outside [0, 65536)");
  m.robot_id(limits::kMaxRobots);
  expect_refused(from_wire(m, kGrid), "robot_id 65536 is outside [0, 65536)");
}

TEST(DdsConvert, RobotStateRefusesCellsOutOfRange) {
  auto m = good_state();
  m.row(5);
  expect_refused(from_wire(m, kGrid), "cell (5, 1) is outside the 5x7 workspace");
  m.row(0);
  m.col(-1);
  expect_refused(from_wire(m, kGrid), "cell (0, -1) is outside the 5x7 workspace");
}

TEST(DdsConvert, RobotStateRefusesUnknownHealthBadHeightAndStrayOffGridCell) {
  auto m = good_state();
  m.health(3);
  expect_refused(from_wire(m, kGrid), "health 3 is not one of ok 0, degraded 1, failed 2");
  m = good_state();
  m.height(limits::kMaxHeight + 1);
  expect_refused(from_wire(m, kGrid), "height 1001 is outside [0, 1000]");
  m = good_state();
  m.on_grid(false);
  expect_refused(from_wire(m, kGrid), "off-grid robot at cell (1, 1)");
  m = good_state();
  m.stamp_ns(-5);
  expect_refused(from_wire(m, kGrid), "stamp_ns -5 is negative");
}

// The acknowledgement (executing_sequence) is an assignment the robot has
// not finished: above the last one it executed, or 0.
TEST(DdsConvert, RobotStateRefusesAnAcknowledgementAtOrBelowWhatItExecuted) {
  auto m = good_state();
  m.sequence_number(7);
  m.executing_sequence(0);
  EXPECT_TRUE(from_wire(m, kGrid));
  m.executing_sequence(8);
  EXPECT_TRUE(from_wire(m, kGrid));
  m.executing_sequence(7);
  expect_refused(from_wire(m, kGrid),
                 "RobotState_: executing_sequence 7 is not above sequence_number 7");
  m.executing_sequence(3);
  expect_refused(from_wire(m, kGrid), "executing_sequence 3 is not above sequence_number 7");
  m.executing_sequence(UINT64_MAX);
  expect_refused(from_wire(m, kGrid), "executing_sequence 18446744073709551615 is above the limit");
}

// What a robot's state says of an outstanding assignment: only the
// assignment itself, or a later one executed, acknowledges it.
TEST(DdsConvert, AcknowledgementOfAnOutstandingAssignment) {
  RobotStatus s;
  s.sequence = 4;
  EXPECT_EQ(acknowledgement(s, 5), Acknowledgement::None);  // not received (yet)
  s.executing = 5;
  EXPECT_EQ(acknowledgement(s, 5), Acknowledgement::Received);
  s.executing = 0;
  s.sequence = 5;
  EXPECT_EQ(acknowledgement(s, 5), Acknowledgement::Received);  // done; its result is coming
  s.sequence = 3;
  s.executing = 4;
  EXPECT_EQ(acknowledgement(s, 5), Acknowledgement::Stale);  // a state from before it took 5
  s.executing = 9;
  EXPECT_EQ(acknowledgement(s, 5), Acknowledgement::Unknown);  // 9 was never sent
}

msg::dds_::Assignment_ good_assignment() {
  Assignment a;
  a.robot = 2;
  a.sequence = 5;
  a.tick = 10;
  a.action = RobotAction::Move;
  a.cell = kGrid.index(2, 3);
  return to_wire(a, kGrid);
}

TEST(DdsConvert, AssignmentRefusesMalformedSamples) {
  auto m = good_assignment();
  m.robot_id(70000);
  expect_refused(from_wire(m, kGrid), "Assignment_: robot_id 70000 is outside [0, 65536)");
  m = good_assignment();
  m.action(6);
  expect_refused(from_wire(m, kGrid), "action 6 is not one of enter 0, move 1");
  m = good_assignment();
  m.row(-3);
  expect_refused(from_wire(m, kGrid), "cell (-3, 3) is outside the 5x7 workspace");
  m = good_assignment();
  m.col(7);
  expect_refused(from_wire(m, kGrid), "cell (2, 7) is outside the 5x7 workspace");
  m = good_assignment();
  m.sequence_number(0);
  expect_refused(from_wire(m, kGrid), "sequence_number 0");
  m = good_assignment();
  m.tick(-1);
  expect_refused(from_wire(m, kGrid), "tick -1 is outside");
  m = good_assignment();
  m.carry(true);
  expect_refused(from_wire(m, kGrid), "carry is set on an action other than enter");
  m = good_assignment();
  m.action(msg::dds_::Assignment_Constants::ACTION_EXIT);
  expect_refused(from_wire(m, kGrid), "exit names cell (2, 3); it takes none");
  m.action(msg::dds_::Assignment_Constants::ACTION_WAIT);
  expect_refused(from_wire(m, kGrid), "wait names cell (2, 3); it takes none");
}

TEST(DdsConvert, ActionResultRefusesMalformedSamples) {
  ActionResult r;
  r.robot = 3;
  r.action = RobotAction::Remove;
  r.cell = kGrid.index(0, 0);
  const auto good = to_wire(r, kGrid);
  ASSERT_TRUE(from_wire(good, kGrid));
  auto m = good;
  m.status(2);
  expect_refused(from_wire(m, kGrid), "ActionResult_: status 2 is not one of done 0, failed 1");
  m = good;
  m.robot_id(-7);
  expect_refused(from_wire(m, kGrid), "robot_id -7 is outside");
  m = good;
  m.action(200);
  expect_refused(from_wire(m, kGrid), "action 200 is not one of");
  m = good;
  m.row(100);
  expect_refused(from_wire(m, kGrid), "cell (100, 0) is outside the 5x7 workspace");
}

msg::dds_::WorldState_ good_world() {
  WorldSnapshot w;
  w.version = 3;
  w.heights = termes::test::matrix({{0, 1, 2}, {3, 4, 5}});
  w.last_change = WorldChange{.robot = 1, .cell = 4, .delta = -1};
  return to_wire(w);
}

TEST(DdsConvert, WorldStateRefusesHeightMatrixSizeMismatch) {
  auto m = good_world();
  m.heights().pop_back();
  expect_refused(from_wire(m), "WorldState_: 5 heights for a 2x3 workspace; expected 6");
  m = good_world();
  m.rows(3);
  expect_refused(from_wire(m), "6 heights for a 3x3 workspace; expected 9");
}

TEST(DdsConvert, WorldStateRefusesBadSizesHeightsAndChanges) {
  auto m = good_world();
  m.rows(0);
  expect_refused(from_wire(m), "a 0x3 workspace");
  m = good_world();
  m.rows(1 << 20);
  m.cols(1 << 20);  // 2^40 cells: refused before anything is allocated
  expect_refused(from_wire(m), "a 1048576x1048576 workspace");
  m = good_world();
  m.heights()[2] = -1;
  expect_refused(from_wire(m), "cell (0, 2): height -1 is outside [0, 1000]");
  m = good_world();
  m.change_delta(2);
  expect_refused(from_wire(m), "change_delta 2 is neither +1 nor -1");
  m = good_world();
  m.change_robot_id(-2);
  expect_refused(from_wire(m), "change_robot_id -2 is outside");
  m = good_world();
  m.change_col(3);
  expect_refused(from_wire(m), "change cell (1, 3) is outside the 2x3 workspace");
  m = good_world();
  m.change_row(0);
  m.change_col(0);
  m.change_delta(1);  // placed on (0, 0), which has height 0
  expect_refused(from_wire(m), "a block was placed on (0, 0), but its height is 0");
  m = good_world();
  m.version(0);
  expect_refused(from_wire(m), "version 0 names a change");
  m = good_world();
  m.world_id(-1);
  expect_refused(from_wire(m), "world_id -1 is negative");
}

TEST(DdsConvert, BuildProgressRefusesInconsistentCounts) {
  const auto good = to_wire(BuildProgress{.operations_done = 1, .operations_total = 2});
  ASSERT_TRUE(from_wire(good));
  auto m = good;
  m.operations_done(3);
  expect_refused(from_wire(m),
                 "BuildProgress_: operations_done 3 is outside [0, operations_total 2]");
  m = good;
  m.operations_total(-1);
  expect_refused(from_wire(m), "operations_total -1 is outside");
  m = good;
  m.robots_active(limits::kMaxRobots + 1);
  expect_refused(from_wire(m), "robots_active 65537 is outside");
  m = good;
  m.tick(-4);
  expect_refused(from_wire(m), "tick -4 is outside");
  m = good;
  m.reassignments(-1);
  expect_refused(from_wire(m), "reassignments -1 is negative");
  m = good;
  m.coordinator_id(-1);
  expect_refused(from_wire(m), "coordinator_id -1 is negative");
}

TEST(DdsConvert, CoordinatorPresenceRoundTripAndRefusals) {
  const CoordinatorPresence p{.instance = 0x1234'5678'9abc'def0,
                              .started_ns = 1'700'000'000'000'000'000,
                              .assigning = true,
                              .coordinator = 3,
                              .pid = 4242,
                              .host = "builder-1"};
  const auto back = from_wire(to_wire(p));
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->instance, p.instance);
  EXPECT_EQ(back->started_ns, p.started_ns);
  EXPECT_TRUE(back->assigning);
  EXPECT_EQ(back->coordinator, 3);
  EXPECT_EQ(back->pid, 4242);
  EXPECT_EQ(back->host, "builder-1");

  auto m = to_wire(p);
  m.instance(0);
  expect_refused(from_wire(m), "CoordinatorPresence_: instance 0");
  m = to_wire(p);
  m.started_ns(-1);
  expect_refused(from_wire(m), "started_ns -1 is negative");
  m = to_wire(p);
  m.pid(-2);
  expect_refused(from_wire(m), "pid -2 is negative");
  m = to_wire(p);
  m.coordinator_id(-3);
  expect_refused(from_wire(m), "coordinator_id -3 is negative");
  m = to_wire(p);
  m.host(std::string(300, 'h'));
  expect_refused(from_wire(m), "host is 300 characters long, over 255");
  m.host(std::string("a\nb"));
  expect_refused(from_wire(m), "host holds a NUL or a line break");
}

// Of two coordinators, exactly one keeps the domain: one assigning over
// one that is not, whatever the clocks; else the first started; on a tie,
// the lower instance id.
TEST(DdsConvert, OneOfTwoCoordinatorsOutranksTheOther) {
  CoordinatorPresence first{.instance = 9, .started_ns = 100};
  CoordinatorPresence later{.instance = 2, .started_ns = 200};
  EXPECT_TRUE(outranks(first, later));
  EXPECT_FALSE(outranks(later, first));
  later.assigning = true;
  EXPECT_TRUE(outranks(later, first));
  EXPECT_FALSE(outranks(first, later));
  first.assigning = true;  // both assigning (a partition healed): the first started
  EXPECT_TRUE(outranks(first, later));
  EXPECT_FALSE(outranks(later, first));
  later.started_ns = first.started_ns;  // a tie on the clock
  EXPECT_TRUE(outranks(later, first));
  EXPECT_FALSE(outranks(first, later));
  EXPECT_FALSE(outranks(first, first));
}

TEST(DdsConvert, ValueOfAFailureIsABug) {
  const auto d = Decoded<int>::failure("X_: broken");
  EXPECT_FALSE(d);
  EXPECT_EQ(d.error(), "X_: broken");
  EXPECT_THROW((void)d.value(), std::logic_error);
}

}  // namespace
}  // namespace termes::dds

namespace termes::dds {
namespace {

TEST(DdsConvert, WorldStateCarriesTickRejectedRobotsAndChanges) {
  WorldSnapshot w;
  w.version = 2;
  w.heights = termes::test::matrix({{0, 1, 1}, {0, 0, 0}});
  w.last_change = WorldChange{.robot = 9, .cell = 2, .delta = 1};
  w.tick = 40;
  w.rejected = 1;
  w.pending = 3;
  w.robots = {{.robot = 2, .cell = 3, .carrying = true, .sequence = 17},
              {.robot = 9, .cell = -1, .carrying = false, .sequence = 4}};
  w.changes = {0, 1, 1, 0, 0, 0};
  const auto back = from_wire(to_wire(w));
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->tick, 40);
  EXPECT_EQ(back->rejected, 1u);
  EXPECT_EQ(back->pending, 3);
  EXPECT_EQ(back->robots, w.robots);
  EXPECT_EQ(back->changes, w.changes);
}

TEST(DdsConvert, WorldStateRefusesInconsistentRobotsAndChanges) {
  WorldSnapshot w;
  w.heights = termes::test::matrix({{0, 0}, {0, 0}});
  w.robots = {{.robot = 1, .cell = 0}, {.robot = 2, .cell = 3}};
  const auto good = to_wire(w);
  ASSERT_TRUE(from_wire(good));
  auto m = good;
  m.robot_cols().pop_back();
  expect_refused(from_wire(m), "robot sequences of different lengths");
  m = good;
  m.robot_ids()[1] = 1;
  expect_refused(from_wire(m), "robot_ids are not strictly increasing at robot 1");
  m = good;
  m.robot_rows()[1] = 0;
  m.robot_cols()[1] = 0;
  expect_refused(from_wire(m), "robot 2 stands on (0, 0), which another robot occupies");
  m = good;
  m.robot_rows()[0] = 5;
  expect_refused(from_wire(m), "robot 1: cell (5, 0) is outside the 2x2 workspace");
  m = good;
  m.changes({1, 2, 3});
  expect_refused(from_wire(m), "3 change counts for a 2x2 workspace");
  m = good;
  m.tick(-1);
  expect_refused(from_wire(m), "tick -1 is outside");
  m = good;
  m.pending(-2);
  expect_refused(from_wire(m), "pending -2 is outside");
}

TEST(DdsConvert, AssignmentCarriesHowManyRobotsActInItsTick) {
  Assignment a;
  a.robot = 3;
  a.action = RobotAction::Move;
  a.cell = kGrid.index(1, 1);
  a.tick_robots = 12;
  const auto back = from_wire(to_wire(a, kGrid), kGrid);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->tick_robots, 12);
  auto m = to_wire(a, kGrid);
  m.tick_robots(0);
  expect_refused(from_wire(m, kGrid), "tick_robots 0 is outside [1, 65536]");
}

TEST(DdsConvert, SequenceNumbersPastTheLimitAreRefusedSoTheNextCannotWrap) {
  constexpr uint64_t kOver = limits::kMaxSequence + 1;
  auto state = good_state();
  state.sequence_number(limits::kMaxSequence);
  EXPECT_TRUE(from_wire(state, kGrid));
  state.sequence_number(UINT64_MAX);
  expect_refused(from_wire(state, kGrid), "RobotState_: sequence_number 18446744073709551615");

  Assignment a;
  a.robot = 3;
  a.sequence = kOver;
  a.action = RobotAction::Move;
  a.cell = kGrid.index(1, 1);
  expect_refused(from_wire(to_wire(a, kGrid), kGrid), "Assignment_: sequence_number");

  ActionResult r;
  r.robot = 3;
  r.sequence = kOver;
  r.action = RobotAction::Move;
  r.cell = kGrid.index(1, 1);
  expect_refused(from_wire(to_wire(r, kGrid), kGrid), "ActionResult_: sequence_number");

  WorldSnapshot w;
  w.heights = termes::test::matrix({{0, 0}, {0, 0}});
  w.robots = {{.robot = 1, .cell = 0, .sequence = kOver}};
  expect_refused(from_wire(to_wire(w)), "robot 1: sequence_number");
}

// A payload the generated deserialize throws on (a bad encapsulation
// header, found by fuzz/dds.cpp) is refused by the registered type, and
// the sample it leaves behind is refused by from_wire.
TEST(DdsGuardedType, AnUndecodablePayloadNeitherThrowsNorPassesFromWire) {
  RobotStateType type;
  wire::RobotState_ sample = good_state();
  ASSERT_TRUE(from_wire(sample, kGrid));
  const unsigned char bytes[] = {0x00, 0x01, 0x01, 0x00, 0x00};
  eprosima::fastrtps::rtps::SerializedPayload_t payload(sizeof bytes);
  std::copy(std::begin(bytes), std::end(bytes), payload.data);
  payload.length = sizeof bytes;
  const uint64_t before = undecodable_samples().load();
  bool ok = true;
  EXPECT_NO_THROW(ok = type.deserialize(&payload, &sample));
  EXPECT_FALSE(ok);
  EXPECT_EQ(undecodable_samples().load(), before + 1);
  expect_refused(from_wire(sample, kGrid), "robot_id -1");

  // A good header and too few bytes for the fields.
  wire::WorldState_ world;
  WorldStateType world_type;
  const unsigned char header[] = {0x00, 0x01, 0x00, 0x00, 0x07};
  std::copy(std::begin(header), std::end(header), payload.data);
  payload.length = sizeof header;
  EXPECT_NO_THROW(ok = world_type.deserialize(&payload, &world));
  EXPECT_FALSE(ok);
  expect_refused(from_wire(world), "world_id -1 is negative");
}

}  // namespace
}  // namespace termes::dds
