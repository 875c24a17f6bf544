// The TERMES timing model that the simulated driver sleeps by and the
// coordinator sums into makespan_seconds.
#include <gtest/gtest.h>

#include "termes/robot_agent/ActionTimes.hpp"

namespace termes::robot_agent {
namespace {

const Grid kGrid{4, 5};
const ActionTimes kTimes;

TEST(ActionTimes, DefaultsAreTheTermesFigures) {
  EXPECT_DOUBLE_EQ(kTimes.move, 7.6);
  EXPECT_DOUBLE_EQ(kTimes.climb_up, 19.0);
  EXPECT_DOUBLE_EQ(kTimes.climb_down, 10.9);
  EXPECT_DOUBLE_EQ(kTimes.turn, 6.4);
  EXPECT_DOUBLE_EQ(kTimes.pick_up, 5.6);
  EXPECT_DOUBLE_EQ(kTimes.place, 21.6);
}

TEST(ActionTimes, EnteringFacesInwardAndPicksUpItsBlockFirst) {
  const auto flat =
      time_action(kTimes, kGrid, {}, RobotAction::Enter, kGrid.index(0, 2), false, 0, 0);
  EXPECT_DOUBLE_EQ(flat.seconds, 7.6);
  EXPECT_EQ(flat.after.cell, kGrid.index(0, 2));
  EXPECT_EQ(flat.after.heading, Heading::South);
  const auto up = time_action(kTimes, kGrid, {}, RobotAction::Enter, kGrid.index(2, 4), true, 0, 1);
  EXPECT_DOUBLE_EQ(up.seconds, 5.6 + 19.0);
  EXPECT_EQ(up.after.heading, Heading::West);
}

TEST(ActionTimes, MovesTurnThenStepClimbOrDescend) {
  const Pose south{kGrid.index(1, 2), Heading::South};
  EXPECT_DOUBLE_EQ(
      time_action(kTimes, kGrid, south, RobotAction::Move, kGrid.index(2, 2), false, 1, 1).seconds,
      7.6);
  const auto left =
      time_action(kTimes, kGrid, south, RobotAction::Move, kGrid.index(1, 1), false, 1, 2);
  EXPECT_DOUBLE_EQ(left.seconds, 6.4 + 19.0);  // a quarter turn, then up
  EXPECT_EQ(left.after.heading, Heading::West);
  EXPECT_DOUBLE_EQ(
      time_action(kTimes, kGrid, south, RobotAction::Move, kGrid.index(0, 2), false, 2, 1).seconds,
      2 * 6.4 + 10.9);  // about turn, then down
}

TEST(ActionTimes, BlocksAndExitsAndWaits) {
  const Pose east{kGrid.index(1, 1), Heading::East};
  EXPECT_DOUBLE_EQ(
      time_action(kTimes, kGrid, east, RobotAction::Place, kGrid.index(1, 2), false, 0, 0).seconds,
      21.6);
  EXPECT_DOUBLE_EQ(
      time_action(kTimes, kGrid, east, RobotAction::Remove, kGrid.index(2, 1), false, 0, 1).seconds,
      6.4 + 5.6);
  EXPECT_DOUBLE_EQ(
      time_action(kTimes, kGrid, {}, RobotAction::Place, kGrid.index(0, 0), false, 0, 0).seconds,
      5.6 + 21.6);  // from the reservoir: pick a block up, then place it
  const Pose edge{kGrid.index(0, 3), Heading::South};
  const auto out = time_action(kTimes, kGrid, edge, RobotAction::Exit, -1, false, 1, 0);
  EXPECT_DOUBLE_EQ(out.seconds, 2 * 6.4 + 10.9);
  EXPECT_EQ(out.after.cell, -1);
  EXPECT_DOUBLE_EQ(time_action(kTimes, kGrid, edge, std::nullopt, -1, false, 0, 0).seconds, 0);
}

}  // namespace
}  // namespace termes::robot_agent
