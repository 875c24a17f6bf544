// sim::WorldModel, the tick-by-tick world shared by check_schedule and the
// world node: a refused tick leaves no trace, a vanished robot frees its
// cell, and robot ids are the callers' own (sparse, large).
#include <gtest/gtest.h>

#include <vector>

#include "support/Matrices.hpp"
#include "termes/sim/WorldModel.hpp"

namespace termes::sim {
namespace {

using test::matrix;

ScheduleEvent ev(int64_t t, int32_t k, RobotAction a, int32_t cell = -1, bool carry = false) {
  return {t, k, a, cell, carry};
}

TEST(WorldModel, AppliesALegalTickJointly) {
  WorldModel w(matrix({{0, 0, 0}, {0, 0, 0}}));
  // Robot 7 enters with a block while robot 900 places from the reservoir.
  const std::vector<ScheduleEvent> t0 = {ev(0, 7, RobotAction::Enter, 0, true),
                                         ev(0, 900, RobotAction::Place, 2)};
  ASSERT_FALSE(w.apply_tick(0, t0));
  EXPECT_EQ(w.cell_of(7), 0);
  EXPECT_TRUE(w.carrying(7));
  EXPECT_EQ(w.cell_of(900), WorldModel::kOffGrid);
  EXPECT_EQ(w.height(2), 1);
  EXPECT_EQ(w.operations(), 1);
  const std::vector<ScheduleEvent> t1 = {ev(1, 7, RobotAction::Place, 1)};
  ASSERT_FALSE(w.apply_tick(1, t1));
  EXPECT_EQ(w.height(1), 1);
  EXPECT_FALSE(w.carrying(7));
  EXPECT_EQ(w.operations(), 2);
}

TEST(WorldModel, RefusesAnIllegalTickWholeAndChangesNothing) {
  WorldModel w(matrix({{0, 0, 0}, {0, 0, 0}}));
  ASSERT_FALSE(w.apply_tick(0, std::vector{ev(0, 1, RobotAction::Enter, 0, true)}));
  const HeightMap before = w.heights();
  // Robot 1's place is legal alone; robot 2 enters onto the cell it changes.
  const std::vector<ScheduleEvent> bad = {ev(1, 1, RobotAction::Place, 1),
                                          ev(1, 2, RobotAction::Enter, 1)};
  const auto v = w.apply_tick(1, bad);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->rule, ScheduleRule::OpOnOccupiedCell);
  EXPECT_EQ(v->tick, 1);
  EXPECT_EQ(w.heights(), before);
  EXPECT_EQ(w.cell_of(2), WorldModel::kOffGrid);
  EXPECT_TRUE(w.carrying(1));
  EXPECT_EQ(w.operations(), 0);
  // The refused claims are forgotten: the same cell is free next tick.
  ASSERT_FALSE(w.apply_tick(2, std::vector{ev(2, 2, RobotAction::Enter, 1)}));
  EXPECT_EQ(w.occupant(1), 2);
}

TEST(WorldModel, RefusesMalformedTicks) {
  WorldModel w(matrix({{0, 0}, {0, 0}}));
  const auto wrong_tick = w.apply_tick(3, std::vector{ev(2, 0, RobotAction::Enter, 0)});
  ASSERT_TRUE(wrong_tick);
  EXPECT_EQ(wrong_tick->rule, ScheduleRule::Malformed);
  const auto unsorted = w.apply_tick(
      0, std::vector{ev(0, 2, RobotAction::Enter, 0), ev(0, 1, RobotAction::Enter, 1)});
  ASSERT_TRUE(unsorted);
  EXPECT_EQ(unsorted->rule, ScheduleRule::Malformed);
  const auto outside = w.apply_tick(0, std::vector{ev(0, 0, RobotAction::Enter, 4)});
  ASSERT_TRUE(outside);
  EXPECT_EQ(outside->rule, ScheduleRule::Malformed);
  EXPECT_TRUE(w.robots_on_grid().empty());
}

TEST(WorldModel, ARobotThatFailedToLeaveBlocksTheRobotsFollowingIt) {
  WorldModel w(matrix({{0, 0, 0, 0}, {0, 0, 0, 0}}));
  // Robots 3, 2, 1 in a row on cells 0, 1, 2, and robot 9 on cell 4.
  ASSERT_FALSE(w.apply_tick(0, std::vector{ev(0, 1, RobotAction::Enter, 0)}));
  ASSERT_FALSE(w.apply_tick(1, std::vector{ev(1, 1, RobotAction::Move, 1)}));
  ASSERT_FALSE(w.apply_tick(
      2, std::vector{ev(2, 1, RobotAction::Move, 2), ev(2, 2, RobotAction::Enter, 0)}));
  ASSERT_FALSE(
      w.apply_tick(3, std::vector{ev(3, 2, RobotAction::Move, 1), ev(3, 3, RobotAction::Enter, 0),
                                  ev(3, 9, RobotAction::Enter, 4)}));
  // Each follows the one ahead, robot 9 onto robot 3's cell: legal whole.
  const std::vector<ScheduleEvent> t4 = {
      ev(4, 1, RobotAction::Move, 3), ev(4, 2, RobotAction::Move, 2),
      ev(4, 3, RobotAction::Move, 1), ev(4, 9, RobotAction::Move, 0)};
  WorldModel whole = w;
  EXPECT_FALSE(whole.apply_tick(4, t4));
  // Robot 1 did not move: robot 2 cannot follow it, so neither can robot 3,
  // nor robot 9 onto robot 3's cell. Without those, the tick is legal.
  const std::vector<int32_t> staying = {1};
  const auto blocked = w.blocked_arrivals(t4, staying);
  EXPECT_EQ(blocked, (std::vector<int32_t>{2, 3, 9}));
  EXPECT_TRUE(w.apply_tick(4, std::vector{t4[1], t4[2], t4[3]}));  // robot 2 collides
  EXPECT_FALSE(w.apply_tick(4, std::vector<ScheduleEvent>{}));
  // Nothing blocks when the staying robot stood in nobody's way.
  EXPECT_TRUE(w.blocked_arrivals(std::vector{t4[3]}, std::vector<int32_t>{2}).empty());
}

TEST(WorldModel, AVanishedRobotLeavesTheGridAndLosesItsBlock) {
  WorldModel w(matrix({{0, 0, 0}, {0, 0, 0}}));
  ASSERT_FALSE(w.apply_tick(0, std::vector{ev(0, 4, RobotAction::Enter, 0, true)}));
  w.remove_robot(4);
  EXPECT_EQ(w.cell_of(4), WorldModel::kOffGrid);
  EXPECT_FALSE(w.carrying(4));
  EXPECT_EQ(w.occupant(0), -1);
  // Another robot may now enter where it stood; the first is off-grid.
  ASSERT_FALSE(w.apply_tick(1, std::vector{ev(1, 5, RobotAction::Enter, 0)}));
  ASSERT_FALSE(w.apply_tick(2, std::vector{ev(2, 4, RobotAction::Enter, 2)}))
      << "off-grid, so it may enter again";
  EXPECT_FALSE(w.carrying(4));
}

TEST(WorldModel, PlacesRobotsToRestoreASavedWorld) {
  WorldModel w(matrix({{1, 0}, {0, 0}}));
  ASSERT_TRUE(w.place_robot(3, 0, true));
  EXPECT_FALSE(w.place_robot(4, 0, false)) << "occupied";
  EXPECT_FALSE(w.place_robot(4, 9, false)) << "outside";
  EXPECT_EQ((w.robots_on_grid()), (std::vector<std::pair<int32_t, int32_t>>{{3, 0}}));
  ASSERT_FALSE(w.apply_tick(0, std::vector{ev(0, 3, RobotAction::Exit)}));
  EXPECT_TRUE(w.robots_on_grid().empty());
}

}  // namespace
}  // namespace termes::sim
