// The independent multi-robot schedule checker. Style: legal hand-made
// schedules first (including the allowed near-conflicts), then one broken
// schedule per rule, each asserting the specific rule, tick and robot.
#include <cctype>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/Matrices.hpp"
#include "termes/core/Schedule.hpp"
#include "termes/sim/RestartSafety.hpp"
#include "termes/sim/ScheduleChecker.hpp"

namespace {

using termes::Grid;
using termes::HeightMap;
using termes::RobotAction;
using termes::Schedule;
using termes::ScheduleEvent;
using termes::sim::check_schedule;
using termes::sim::rule_name;
using termes::sim::ScheduleCheckResult;
using termes::sim::ScheduleRule;
using ::testing::HasSubstr;

using termes::test::matrix;

/// Builds a schedule event by event, in (tick, robot) order, with cells
/// given as (row, col).
class Build {
 public:
  Build(const HeightMap& target, int32_t robots) {
    s_.workspace = termes::grid_of(target);
    s_.target = target;
    s_.robots = robots;
  }
  Build& initial(const HeightMap& m) {
    s_.initial = m;
    return *this;
  }
  Build& enter(int64_t t, int32_t k, int32_t r, int32_t c, bool carry = false) {
    return add(t, k, RobotAction::Enter, r, c, carry);
  }
  Build& move(int64_t t, int32_t k, int32_t r, int32_t c) {
    return add(t, k, RobotAction::Move, r, c);
  }
  Build& place(int64_t t, int32_t k, int32_t r, int32_t c) {
    return add(t, k, RobotAction::Place, r, c);
  }
  Build& remove(int64_t t, int32_t k, int32_t r, int32_t c) {
    return add(t, k, RobotAction::Remove, r, c);
  }
  Build& exit(int64_t t, int32_t k) {
    s_.events.push_back({t, k, RobotAction::Exit, -1, false});
    return *this;
  }
  /// The schedule, with the makespan one past the last event unless given.
  Schedule done(std::optional<int64_t> makespan = std::nullopt) const {
    Schedule s = s_;
    s.makespan = makespan.value_or(s.events.empty() ? 0 : s.events.back().tick + 1);
    return s;
  }

 private:
  Build& add(int64_t t, int32_t k, RobotAction a, int32_t r, int32_t c, bool carry = false) {
    s_.events.push_back({t, k, a, s_.workspace.index(r, c), carry});
    return *this;
  }
  Schedule s_;
};

void expect_legal(const Schedule& s) {
  const ScheduleCheckResult r = check_schedule(s);
  EXPECT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r.message(), r.ok() ? "ok" : r.message());
  EXPECT_EQ(r.makespan, s.makespan);
  EXPECT_EQ(r.operations, s.operations());
}

/// Two robots build the staircase [1, 2, 3] on a 1x3 strip. Robot 1 enters
/// (0, 0) as robot 0 moves off it (tick 3), and as robot 0 exits it (tick 9).
Schedule staircase() {
  return Build(matrix({{1, 2, 3}}), 2)
      .place(0, 0, 0, 2)  // from the reservoir: (0, 0, 1)
      .place(0, 1, 0, 1)  // (0, 1, 1), a different cell in the same tick
      .place(1, 0, 0, 0)  // (1, 1, 1)
      .enter(2, 0, 0, 0, true)
      .move(3, 0, 0, 1)
      .enter(3, 1, 0, 0, true)  // into the cell robot 0 leaves
      .place(4, 0, 0, 2)        // (1, 1, 2)
      .move(5, 0, 0, 2)
      .place(6, 1, 0, 1)  // (1, 2, 2)
      .move(7, 0, 0, 1)
      .exit(7, 1)  // robot 1 fetches another block
      .move(8, 0, 0, 0)
      .exit(9, 0)
      .enter(9, 1, 0, 0, true)  // onto the cell robot 0 exits from
      .move(10, 1, 0, 1)
      .place(11, 1, 0, 2)  // (1, 2, 3)
      .move(12, 1, 0, 0)
      .exit(13, 1)
      .done();
}

TEST(ScheduleChecker, AcceptsTwoRobotsBuildingAStaircase) {
  const Schedule s = staircase();
  const ScheduleCheckResult r = check_schedule(s);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r.message(), "ok");
  EXPECT_EQ(r.makespan, 14);
  EXPECT_EQ(r.operations, 6);
}

TEST(ScheduleChecker, AcceptsAOneCellTowerPlacedFromTheReservoir) {
  // Robot 0 never acts; robot 1 places from outside, as if standing at height 0.
  const Schedule s = Build(matrix({{1}}), 2).place(0, 1, 0, 0).done();
  const ScheduleCheckResult r = check_schedule(s);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r.makespan, 1);
  EXPECT_EQ(r.operations, 1);
}

TEST(ScheduleChecker, AcceptsAnEmptyScheduleWhenStartIsTarget) {
  const ScheduleCheckResult r = check_schedule(Build(matrix({{0, 0}}), 3).done());
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r.makespan, 0);
  EXPECT_EQ(r.operations, 0);
}

TEST(ScheduleChecker, AllowsFollowingIntoVacatedCells) {
  // A convoy: robot 1 enters where robot 0 moved off, moves where robot 0
  // moved off, and moves onto the cell robot 0 exits from.
  expect_legal(Build(matrix({{0, 0, 0}}), 2)
                   .enter(0, 0, 0, 0)
                   .move(1, 0, 0, 1)
                   .enter(1, 1, 0, 0)
                   .move(2, 0, 0, 2)
                   .move(2, 1, 0, 1)
                   .exit(3, 0)
                   .move(3, 1, 0, 2)
                   .exit(4, 1)
                   .done());
}

TEST(ScheduleChecker, AllowsEnteringACellAnotherRobotExits) {
  expect_legal(
      Build(matrix({{0}}), 2).enter(0, 0, 0, 0).exit(1, 0).enter(1, 1, 0, 0).exit(2, 1).done());
}

TEST(ScheduleChecker, AllowsARotationOfFourRobots) {
  // Only two robots trading cells is a swap; a longer cycle is a chain of follows.
  expect_legal(Build(matrix({{0, 0}, {0, 0}}), 4)
                   .enter(0, 0, 0, 0)
                   .enter(0, 1, 0, 1)
                   .enter(0, 2, 1, 1)
                   .enter(0, 3, 1, 0)
                   .move(1, 0, 0, 1)
                   .move(1, 1, 1, 1)
                   .move(1, 2, 1, 0)
                   .move(1, 3, 0, 0)
                   .exit(2, 0)
                   .exit(2, 1)
                   .exit(2, 2)
                   .exit(2, 3)
                   .done());
}

TEST(ScheduleChecker, CarriesARemovedBlockToAnotherCell) {
  // Remove from (0, 1), step down onto it, place onto (0, 2), leave.
  expect_legal(Build(matrix({{0, 0, 1}}), 1)
                   .initial(matrix({{0, 1, 0}}))
                   .enter(0, 0, 0, 0)
                   .remove(1, 0, 0, 1)
                   .move(2, 0, 0, 1)
                   .place(3, 0, 0, 2)
                   .exit(4, 0)
                   .done());
}

TEST(ScheduleChecker, OffGridRobotsUseTheReservoir) {
  // Removing and placing from outside need no block in hand and change no carry state.
  expect_legal(Build(matrix({{0, 1}}), 1)
                   .initial(matrix({{1, 0}}))
                   .enter(0, 0, 0, 1, true)
                   .exit(1, 0)
                   .remove(2, 0, 0, 0)
                   .place(3, 0, 0, 1)
                   .done());
}

TEST(ScheduleChecker, AcceptsALongConvoy) {
  // 500 robots file through a 1x40 corridor, one entering per tick, each
  // following the one ahead: about 20,000 events, every tick crowded.
  constexpr int32_t kRobots = 500, kCols = 40;
  Schedule s;
  s.workspace = Grid{1, kCols};
  s.target = HeightMap::Zero(1, kCols);
  s.robots = kRobots;
  for (int64_t t = 0; t < kRobots + kCols; ++t)
    for (int32_t k = 0; k < kRobots; ++k) {
      const int64_t age = t - k;  // robot k enters at tick k and moves right every tick
      if (age < 0 || age > kCols) continue;
      const auto col = static_cast<int32_t>(age);
      if (age == 0)
        s.events.push_back({t, k, RobotAction::Enter, 0, false});
      else if (age < kCols)
        s.events.push_back({t, k, RobotAction::Move, col, false});
      else
        s.events.push_back({t, k, RobotAction::Exit, -1, false});
    }
  s.makespan = s.events.back().tick + 1;
  expect_legal(s);
}

TEST(ScheduleChecker, EveryRuleHasADistinctKebabCaseName) {
  std::set<std::string> seen;
  for (int i = 0; i <= static_cast<int>(ScheduleRule::MakespanMismatch); ++i) {
    const std::string name(rule_name(static_cast<ScheduleRule>(i)));
    EXPECT_TRUE(seen.insert(name).second) << name;
    EXPECT_FALSE(name.empty());
    for (char ch : name)
      EXPECT_TRUE(std::islower(static_cast<unsigned char>(ch)) || ch == '-') << name;
  }
}

TEST(ScheduleChecker, MessageNamesTickRobotRuleAndDetail) {
  const Schedule s = Build(matrix({{0, 0, 0}}), 2)
                         .enter(0, 0, 0, 0)
                         .enter(0, 1, 0, 2)
                         .move(1, 0, 0, 1)
                         .move(1, 1, 0, 1)
                         .done();
  EXPECT_EQ(check_schedule(s).message(),
            "tick 1 robot 1: collision: robot 0 also arrives on (0, 1)");
  EXPECT_EQ(check_schedule(Build(matrix({{1}}), 1).done()).message(),
            "tick 0: final-height-mismatch: (0, 0) has height 0, the target is 1");
}

// --- one broken schedule per rule ----------------------------------------------

struct Broken {
  std::string name;
  Schedule schedule;
  ScheduleRule rule;
  int64_t tick;
  int32_t robot;
};

void PrintTo(const Broken& b, std::ostream* os) { *os << b.name; }

std::vector<Broken> broken_schedules() {
  const HeightMap strip = matrix({{0, 0, 0}});
  const HeightMap pair = matrix({{0, 0}});
  const HeightMap square = HeightMap::Zero(3, 3);
  Schedule unsorted = Build(pair, 2).enter(1, 0, 0, 0).enter(0, 1, 0, 1).done(2);
  Schedule bad_robot = Build(pair, 1).enter(0, 0, 0, 0).done();
  bad_robot.events[0].robot = 1;
  const Schedule stair = staircase();
  Schedule stair_long = stair, stair_short = stair;
  stair_long.makespan = 15;
  stair_short.makespan = 13;
  using R = ScheduleRule;
  return {
      {"malformed_unsorted", unsorted, R::Malformed, 0, 1},
      {"malformed_robot_id", bad_robot, R::Malformed, 0, 1},
      {"enter_on_grid", Build(pair, 1).enter(0, 0, 0, 0).enter(1, 0, 0, 1).done(), R::EnterOnGrid,
       1, 0},
      {"enter_not_boundary", Build(square, 1).enter(0, 0, 1, 1).done(), R::EnterNotBoundary, 0, 0},
      {"enter_too_high",
       Build(matrix({{2, 0}}), 1).initial(matrix({{2, 0}})).enter(0, 0, 0, 0).done(),
       R::EnterTooHigh, 0, 0},
      {"exit_off_grid", Build(pair, 2).exit(0, 1).done(), R::ExitOffGrid, 0, 1},
      {"exit_not_boundary", Build(square, 1).enter(0, 0, 0, 1).move(1, 0, 1, 1).exit(2, 0).done(),
       R::ExitNotBoundary, 2, 0},
      {"exit_too_high",
       Build(matrix({{1, 2}}), 1)
           .initial(matrix({{1, 2}}))
           .enter(0, 0, 0, 0)
           .move(1, 0, 0, 1)
           .exit(2, 0)
           .done(),
       R::ExitTooHigh, 2, 0},
      {"move_off_grid", Build(pair, 1).move(0, 0, 0, 0).done(), R::MoveOffGrid, 0, 0},
      {"move_not_adjacent", Build(strip, 1).enter(0, 0, 0, 0).move(1, 0, 0, 2).exit(2, 0).done(),
       R::MoveNotAdjacent, 1, 0},
      {"move_too_steep",
       Build(matrix({{0, 2}}), 1)
           .initial(matrix({{0, 2}}))
           .enter(0, 0, 0, 0)
           .move(1, 0, 0, 1)
           .done(),
       R::MoveTooSteep, 1, 0},
      {"place_without_block",
       Build(matrix({{0, 1}}), 1).enter(0, 0, 0, 0, false).place(1, 0, 0, 1).exit(2, 0).done(),
       R::PlaceWithoutBlock, 1, 0},
      {"exit_drops_the_block",
       Build(matrix({{0, 1}}), 1)
           .enter(0, 0, 0, 0, true)
           .exit(1, 0)
           .enter(2, 0, 0, 0, false)
           .place(3, 0, 0, 1)
           .done(),
       R::PlaceWithoutBlock, 3, 0},
      {"place_not_adjacent",
       Build(matrix({{0, 0, 1}}), 1).enter(0, 0, 0, 0, true).place(1, 0, 0, 2).exit(2, 0).done(),
       R::PlaceNotAdjacent, 1, 0},
      {"place_at_the_wrong_height",
       Build(matrix({{0, 2}}), 1)
           .initial(matrix({{0, 1}}))
           .enter(0, 0, 0, 0, true)
           .place(1, 0, 0, 1)
           .exit(2, 0)
           .done(),
       R::PlaceHeightMismatch, 1, 0},
      {"remove_while_carrying",
       Build(pair, 1)
           .initial(matrix({{0, 1}}))
           .enter(0, 0, 0, 0, true)
           .remove(1, 0, 0, 1)
           .exit(2, 0)
           .done(),
       R::RemoveWhileCarrying, 1, 0},
      {"remove_not_adjacent",
       Build(strip, 1)
           .initial(matrix({{0, 0, 1}}))
           .enter(0, 0, 0, 0)
           .remove(1, 0, 0, 2)
           .exit(2, 0)
           .done(),
       R::RemoveNotAdjacent, 1, 0},
      {"remove_at_the_wrong_height",
       Build(matrix({{0, 1}}), 1)
           .initial(matrix({{0, 2}}))
           .enter(0, 0, 0, 0)
           .remove(1, 0, 0, 1)
           .exit(2, 0)
           .done(),
       R::RemoveHeightMismatch, 1, 0},
      {"remove_from_the_ground",
       Build(pair, 1).enter(0, 0, 0, 0).remove(1, 0, 0, 1).exit(2, 0).done(),
       R::RemoveHeightMismatch, 1, 0},
      {"reservoir_place_not_boundary", Build(square, 2).place(0, 1, 1, 1).done(),
       R::ReservoirPlaceNotBoundary, 0, 1},
      {"reservoir_place_height",
       Build(matrix({{2}}), 1).initial(matrix({{1}})).place(0, 0, 0, 0).done(),
       R::ReservoirPlaceHeight, 0, 0},
      {"reservoir_remove_not_boundary",
       Build(square, 1)
           .initial(matrix({{0, 0, 0}, {0, 1, 0}, {0, 0, 0}}))
           .remove(0, 0, 1, 1)
           .done(),
       R::ReservoirRemoveNotBoundary, 0, 0},
      {"reservoir_remove_height",
       Build(matrix({{1}}), 1).initial(matrix({{2}})).remove(0, 0, 0, 0).done(),
       R::ReservoirRemoveHeight, 0, 0},
      {"collision_of_two_movers",
       Build(strip, 2).enter(0, 0, 0, 0).enter(0, 1, 0, 2).move(1, 0, 0, 1).move(1, 1, 0, 1).done(),
       R::Collision, 1, 1},
      {"collision_with_a_waiting_robot",
       Build(pair, 2).enter(0, 0, 0, 0).enter(0, 1, 0, 1).move(1, 0, 0, 1).done(), R::Collision, 1,
       0},
      {"collision_of_two_entries", Build(pair, 2).enter(0, 0, 0, 1).enter(0, 1, 0, 1).done(),
       R::Collision, 0, 1},
      {"collision_with_a_robot_that_acts_in_place",
       Build(matrix({{0, 0, 1}}), 2)
           .enter(0, 0, 0, 1, true)
           .enter(0, 1, 0, 0)
           .place(1, 0, 0, 2)
           .move(1, 1, 0, 1)
           .done(),
       R::Collision, 1, 1},
      {"swap",
       Build(pair, 2).enter(0, 0, 0, 0).enter(0, 1, 0, 1).move(1, 0, 0, 1).move(1, 1, 0, 0).done(),
       R::Swap, 1, 0},
      {"place_onto_an_occupied_cell",
       Build(pair, 2).enter(0, 0, 0, 0, true).enter(0, 1, 0, 1).place(1, 0, 0, 1).done(),
       R::OpOnOccupiedCell, 1, 0},
      {"place_onto_a_cell_being_left",
       Build(strip, 2)
           .enter(0, 0, 0, 0, true)
           .enter(0, 1, 0, 1)
           .place(1, 0, 0, 1)
           .move(1, 1, 0, 2)
           .done(),
       R::OpOnOccupiedCell, 1, 0},
      {"place_onto_a_cell_being_entered",
       Build(strip, 2)
           .enter(0, 0, 0, 0)
           .enter(0, 1, 0, 2, true)
           .move(1, 0, 0, 1)
           .place(1, 1, 0, 1)
           .done(),
       R::OpOnOccupiedCell, 1, 1},
      {"reservoir_remove_from_an_occupied_cell",
       Build(pair, 2).initial(matrix({{1, 0}})).enter(0, 0, 0, 0).remove(1, 1, 0, 0).done(),
       R::OpOnOccupiedCell, 1, 1},
      {"two_robots_change_one_cell",
       Build(matrix({{1}}), 2).place(0, 0, 0, 0).place(0, 1, 0, 0).done(), R::SimultaneousOp, 0, 1},
      {"robot_left_on_grid", Build(pair, 2).enter(0, 1, 0, 0).done(), R::RobotLeftOnGrid, 1, 1},
      {"final_height_mismatch", Build(matrix({{0, 1}}), 1).done(), R::FinalHeightMismatch, 0, -1},
      {"makespan_too_long", stair_long, R::MakespanMismatch, 14, -1},
      {"makespan_too_short", stair_short, R::MakespanMismatch, 14, -1},
  };
}

/// Robot 0 climbs onto the tower in the middle of a 3x3 grid over the step
/// at (0, 1), which robot 1 takes away for a tick and puts back: legal, but
/// a restart in between would find robot 0 with no way down.
Schedule step_taken_away(bool take_it) {
  const HeightMap h = matrix({{0, 1, 0}, {0, 2, 0}, {0, 0, 0}});
  Build b = Build(h, 2).initial(h).enter(0, 0, 0, 1).enter(0, 1, 0, 0).move(1, 0, 1, 1);
  if (take_it) b.remove(2, 1, 0, 1).place(3, 1, 0, 1);
  return b.move(4, 0, 0, 1).exit(4, 1).exit(5, 0).done();
}

TEST(RestartSafety, FindsTheFirstTickARobotCouldNotWalkOff) {
  const Schedule s = step_taken_away(true);
  expect_legal(s);
  const auto stranded = termes::sim::first_stranding(s);
  ASSERT_TRUE(stranded.has_value());
  EXPECT_EQ(stranded->tick, 3);  // the block is gone from the start of tick 3
  EXPECT_EQ(stranded->robot, 0);
  EXPECT_EQ(stranded->cell, s.workspace.index(1, 1));
  EXPECT_EQ(stranded->height, 2);
}

TEST(RestartSafety, AScheduleThatLeavesTheStepAloneStrandsNobody) {
  const Schedule s = step_taken_away(false);
  expect_legal(s);
  EXPECT_FALSE(termes::sim::first_stranding(s).has_value());
  expect_legal(staircase());
  EXPECT_FALSE(termes::sim::first_stranding(staircase()).has_value());
}

class ScheduleCheckerRejects : public ::testing::TestWithParam<Broken> {};

TEST_P(ScheduleCheckerRejects, WithTheRightRuleTickAndRobot) {
  const Broken& b = GetParam();
  const ScheduleCheckResult r = check_schedule(b.schedule);
  ASSERT_FALSE(r.ok()) << "expected " << rule_name(b.rule);
  EXPECT_EQ(r.violation->rule, b.rule) << r.message();
  EXPECT_EQ(r.violation->tick, b.tick) << r.message();
  EXPECT_EQ(r.violation->robot, b.robot) << r.message();
  EXPECT_THAT(r.message(), HasSubstr(std::string(rule_name(b.rule)) + ": "));
}

INSTANTIATE_TEST_SUITE_P(ScheduleChecker, ScheduleCheckerRejects,
                         ::testing::ValuesIn(broken_schedules()),
                         [](const ::testing::TestParamInfo<Broken>& param) {
                           return param.param.name;
                         });

TEST(ScheduleChecker, EveryRuleHasABrokenSchedule) {
  std::set<ScheduleRule> covered;
  for (const Broken& b : broken_schedules()) covered.insert(b.rule);
  for (int i = 0; i <= static_cast<int>(ScheduleRule::MakespanMismatch); ++i)
    EXPECT_TRUE(covered.count(static_cast<ScheduleRule>(i)))
        << rule_name(static_cast<ScheduleRule>(i)) << " has no test";
}

}  // namespace
