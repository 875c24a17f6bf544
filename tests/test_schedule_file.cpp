// termes-schedule/1 files: format_schedule and parse_schedule must round-trip
// every schedule, the text must keep the documented shape (other tools read
// it), and every structural error must be an InputError naming the source,
// line, column and field path.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/Matrices.hpp"
#include "termes/core/InputError.hpp"
#include "termes/core/Limits.hpp"
#include "termes/core/ScheduleFile.hpp"
#include "termes/sim/ScheduleChecker.hpp"

namespace {

using termes::Grid;
using termes::InputError;
using termes::parse_schedule;
using termes::RobotAction;
using termes::Schedule;
using termes::ScheduleEvent;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

using termes::test::matrix;

/// Two robots turn [1, 0, 0] into [0, 1, 0] on a 1x3 strip, using every
/// action on the grid and from the reservoir.
Schedule small_schedule() {
  Schedule s;
  s.workspace = Grid{1, 3};
  s.initial = matrix({{1, 0, 0}});
  s.target = matrix({{0, 1, 0}});
  s.robots = 2;
  s.events = {
      {0, 1, RobotAction::Enter, 2, true},   {1, 1, RobotAction::Place, 1, false},
      {2, 0, RobotAction::Enter, 2, false},  {2, 1, RobotAction::Exit, -1, false},
      {3, 0, RobotAction::Remove, 1, false}, {4, 0, RobotAction::Move, 1, false},
      {5, 0, RobotAction::Place, 2, false},  {6, 0, RobotAction::Remove, 0, false},
      {7, 0, RobotAction::Exit, -1, false},  {8, 0, RobotAction::Remove, 2, false},
      {9, 0, RobotAction::Place, 1, false},
  };
  s.makespan = 10;
  return s;
}

void expect_same_schedule(const Schedule& a, const Schedule& b) {
  EXPECT_EQ(a.workspace.rows, b.workspace.rows);
  EXPECT_EQ(a.workspace.cols, b.workspace.cols);
  ASSERT_EQ(a.initial.has_value(), b.initial.has_value());
  if (a.initial) {
    EXPECT_EQ(*a.initial, *b.initial);
  }
  EXPECT_EQ(a.target, b.target);
  EXPECT_EQ(a.robots, b.robots);
  EXPECT_EQ(a.makespan, b.makespan);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (size_t i = 0; i < a.events.size(); ++i) {
    const ScheduleEvent &x = a.events[i], &y = b.events[i];
    EXPECT_EQ(x.tick, y.tick) << "event " << i;
    EXPECT_EQ(x.robot, y.robot) << "event " << i;
    EXPECT_EQ(x.action, y.action) << "event " << i;
    EXPECT_EQ(x.cell, y.cell) << "event " << i;
    EXPECT_EQ(x.carry, y.carry) << "event " << i;
  }
}

/// The message of the InputError that parsing `text` as "s.json" throws.
std::string parse_error(const std::string& text) {
  try {
    parse_schedule(text, "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return {};
}

/// A 1x3 schedule for two robots whose events start on line 5, one per line.
std::string document(const std::vector<std::string>& events, const std::string& head = "") {
  std::string out = "{\"format\":\"termes-schedule/1\",\"workspace\":{\"rows\":1,\"cols\":3},\n" +
                    head + "\"target\":[[0,0,0]],\n\"robots\":2,\"makespan\":3,\n\"events\":[";
  for (size_t i = 0; i < events.size(); ++i) out += (i ? ",\n" : "\n") + events[i];
  return out + "\n]}\n";
}

TEST(ScheduleFile, RoundTrips) {
  const Schedule s = small_schedule();
  ASSERT_TRUE(termes::sim::check_schedule(s).ok()) << termes::sim::check_schedule(s).message();
  expect_same_schedule(s, parse_schedule(termes::format_schedule(s), "round-trip.json"));
  Schedule no_initial = s;
  no_initial.initial.reset();
  const std::string text = termes::format_schedule(no_initial);
  EXPECT_THAT(text, Not(HasSubstr("initial")));
  expect_same_schedule(no_initial, parse_schedule(text, "round-trip.json"));
}

TEST(ScheduleFile, RoundTripsAnEmptySchedule) {
  Schedule s;
  s.workspace = Grid{2, 2};
  s.target = matrix({{0, 0}, {0, 0}});
  expect_same_schedule(s, parse_schedule(termes::format_schedule(s), "empty.json"));
}

TEST(ScheduleFile, WritesTheDocumentedShape) {
  Schedule s;
  s.workspace = Grid{1, 2};
  s.target = matrix({{0, 1}});
  s.robots = 1;
  s.makespan = 3;
  s.events = {{0, 0, RobotAction::Enter, 0, true},
              {1, 0, RobotAction::Place, 1, false},
              {2, 0, RobotAction::Exit, -1, false}};
  EXPECT_EQ(termes::format_schedule(s),
            "{\"format\":\"termes-schedule/1\",\"workspace\":{\"rows\":1,\"cols\":2},\n"
            "\"target\":[[0,1]],\n"
            "\"robots\":1,\"makespan\":3,\n"
            "\"events\":[\n"
            "[0,0,\"enter\",0,0,1],\n"
            "[1,0,\"place\",0,1],\n"
            "[2,0,\"exit\"]]}\n");
}

TEST(ScheduleFile, BundledExamplesAreLegalAndWrittenByTheWriter) {
  int seen = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(TERMES_DATA_DIR) / "schedules")) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    ++seen;
    const std::string text = termes::read_file_limited(entry.path().string(), 1 << 20);
    const Schedule s = parse_schedule(text, entry.path().string());
    const auto verdict = termes::sim::check_schedule(s);
    EXPECT_TRUE(verdict.ok()) << verdict.message();
    EXPECT_EQ(termes::format_schedule(s), text);
  }
  EXPECT_GE(seen, 2);
}

TEST(ScheduleFile, WritesAndReadsAFile) {
  const Schedule s = small_schedule();
  const auto path = std::filesystem::temp_directory_path() /
                    ("termes_schedule_" + std::to_string(::getpid()) + ".json");
  termes::write_schedule(s, path.string());
  expect_same_schedule(s, termes::read_schedule(path.string()));
  std::filesystem::remove(path);
  EXPECT_THROW(termes::read_schedule(path.string()), InputError);
}

TEST(ScheduleFile, IgnoresUnknownKeysAndAcceptsAnyKeyOrder) {
  const Schedule s = parse_schedule(
      R"({"events":[[0,1,"enter",0,2,0],[1,1,"exit"]],"robots":2,"makespan":2,)"
      R"("comment":{"why":[1,2,"x"]},"target":[[0,0,0]],"workspace":{"cols":3,"rows":1,"z":0},)"
      R"("format":"termes-schedule/1"})",
      "s.json");
  ASSERT_EQ(s.events.size(), 2u);
  EXPECT_EQ(s.events[0].cell, 2);
  EXPECT_EQ(s.events[1].action, RobotAction::Exit);
  EXPECT_EQ(s.events[1].cell, -1);
  EXPECT_FALSE(s.initial.has_value());
}

TEST(ScheduleFile, RejectsUnsortedEventsWithLineAndField) {
  EXPECT_THAT(parse_error(document({R"([1,0,"enter",0,0,0])", R"([0,1,"enter",0,1,0])"})),
              StartsWith("s.json:6:20: events[1]: (tick 0, robot 1) comes after (tick 1, robot 0); "
                         "events must be sorted"));
  EXPECT_THAT(
      parse_error(document({R"([0,1,"enter",0,0,0])", R"([0,0,"enter",0,1,0])"})),
      StartsWith("s.json:6:20: events[1]: (tick 0, robot 0) comes after (tick 0, robot 1)"));
}

TEST(ScheduleFile, RejectsTwoEventsForOneRobotInOneTick) {
  EXPECT_THAT(parse_error(document({R"([0,1,"enter",0,0,0])", R"([0,1,"exit"])"})),
              StartsWith("s.json:6:13: events[1]: a second event for robot 1 at tick 0"));
}

TEST(ScheduleFile, RejectsAnUnknownAction) {
  EXPECT_THAT(parse_error(document({R"([0,0,"jump",0,0])"})),
              StartsWith("s.json:5:12: events[0][2]: unknown action \"jump\""));
}

TEST(ScheduleFile, RejectsABadRobotId) {
  EXPECT_THAT(parse_error(document({R"([0,2,"enter",0,0,0])"})),
              StartsWith("s.json:5:5: events[0][1]: robot 2 is outside [0, 2) robots"));
  EXPECT_THAT(parse_error(document({R"([0,-1,"enter",0,0,0])"})),
              HasSubstr("events[0][1]: -1 is outside"));
  // With "robots" after the events there is no position to give, only the field.
  EXPECT_THAT(parse_error(R"({"format":"termes-schedule/1","workspace":{"rows":1,"cols":1},)"
                          R"("target":[[0]],"makespan":1,"events":[[0,3,"exit"]],"robots":1})"),
              StartsWith("s.json: events[0]: robot 3 is outside [0, 1) robots"));
}

TEST(ScheduleFile, RejectsACellOutsideTheWorkspace) {
  EXPECT_THAT(parse_error(document({R"([0,0,"enter",0,3,0])"})),
              StartsWith("s.json:5:17: events[0][4]: cell (0, 3) is outside the 1x3 workspace"));
  EXPECT_THAT(parse_error(document({R"([0,0,"move",1,0])"})),
              HasSubstr("events[0][4]: cell (1, 0) is outside the 1x3 workspace"));
  EXPECT_THAT(parse_error(R"({"format":"termes-schedule/1","robots":1,"makespan":1,)"
                          R"("events":[[0,0,"place",2,0]],"target":[[0]],)"
                          R"("workspace":{"rows":1,"cols":1}})"),
              StartsWith("s.json: events[0]: cell (2, 0) is outside the 1x1 workspace"));
}

TEST(ScheduleFile, RejectsTheWrongArity) {
  EXPECT_THAT(
      parse_error(document({R"([0,0,"move",0,0,1])"})),
      HasSubstr("events[0][5]: too many elements; expected [tick, robot, action, row, col]"));
  EXPECT_THAT(parse_error(document({R"([0,0,"exit",0,0])"})),
              HasSubstr("events[0][3]: too many elements; expected [tick, robot, \"exit\"]"));
  EXPECT_THAT(parse_error(document({R"([0,0,"enter",0,0])"})),
              HasSubstr("events[0]: missing carry flag; expected [tick, robot, \"enter\", row, "
                        "col, carry]"));
  EXPECT_THAT(parse_error(document({R"([0,0,"place",0])"})), HasSubstr("missing column"));
  EXPECT_THAT(parse_error(document({R"([0,0])"})), HasSubstr("events[0]: missing action"));
  EXPECT_THAT(parse_error(document({R"([])"})), HasSubstr("events[0]: expected [tick, robot"));
  EXPECT_THAT(parse_error(document({R"([0,0,"enter",0,0,2])"})),
              HasSubstr("events[0][5]: 2 is outside [0, 1]"));
  EXPECT_THAT(parse_error(document({R"([0,0,"move","0",0])"})),
              HasSubstr("events[0][3]: expected an integer"));
}

TEST(ScheduleFile, RejectsMissingFields) {
  EXPECT_THAT(parse_error(R"({"format":"termes-schedule/1","workspace":{"rows":1,"cols":1},)"
                          R"("robots":1,"makespan":0,"events":[]})"),
              StartsWith("s.json: missing required field \"target\""));
  EXPECT_THAT(parse_error(R"({"format":"termes-schedule/1","target":[[0]],)"
                          R"("robots":1,"makespan":0,"events":[]})"),
              HasSubstr("missing required field \"workspace\""));
  EXPECT_THAT(parse_error(R"({"format":"termes-schedule/1","workspace":{"rows":1,"cols":1},)"
                          R"("target":[[0]],"makespan":0,"events":[]})"),
              HasSubstr("missing required field \"robots\""));
  EXPECT_THAT(parse_error(R"({"format":"termes-schedule/1","workspace":{"rows":1,"cols":1},)"
                          R"("target":[[0]],"robots":1,"events":[]})"),
              HasSubstr("missing required field \"makespan\""));
  EXPECT_THAT(parse_error(R"({"format":"termes-schedule/1","workspace":{"rows":1,"cols":1},)"
                          R"("target":[[0]],"robots":1,"makespan":0})"),
              HasSubstr("missing required field \"events\""));
  EXPECT_THAT(parse_error(R"({"workspace":{"rows":1,"cols":1},"target":[[0]],"robots":1,)"
                          R"("makespan":0,"events":[]})"),
              HasSubstr("missing required field \"format\""));
  EXPECT_THAT(parse_error(R"({"format":"termes-schedule/1","workspace":{"rows":1}})"),
              HasSubstr("workspace: missing required field \"cols\""));
}

TEST(ScheduleFile, RejectsWrongSizesAndLimits) {
  using namespace termes::limits;
  EXPECT_THAT(parse_error(document({}, "\"initial\":[[0,0]],\n")),
              StartsWith("s.json: initial: 1x2, expected the 1x3 workspace"));
  EXPECT_THAT(parse_error(document({}, "\"initial\":[[0,1001,0]],\n")),
              StartsWith("s.json:2:15: initial[0][1]: 1001 is outside [0, 1000]"));
  EXPECT_THAT(
      parse_error(R"({"format":"termes-schedule/1","workspace":{"rows":40000,"cols":40000}})"),
      HasSubstr("workspace: 40000x40000 is larger than the limit of 33554432 cells"));
  EXPECT_THAT(parse_error(R"({"format":"termes-schedule/1","robots":65537})"),
              HasSubstr("robots: 65537 is outside [0, 65536]"));
  EXPECT_THAT(parse_error(R"({"format":"termes-schedule/1","makespan":)" +
                          std::to_string(kMaxMakespan + 1) + "}"),
              HasSubstr("makespan: " + std::to_string(kMaxMakespan + 1) + " is outside"));
  EXPECT_THAT(parse_error(document({"[" + std::to_string(kMaxMakespan) + R"(,0,"exit"])"})),
              HasSubstr("events[0][0]: " + std::to_string(kMaxMakespan) + " is outside"));
  EXPECT_THAT(parse_error(R"({"format":"termes-plan/1"})"),
              HasSubstr("format: unsupported format \"termes-plan/1\""));
  EXPECT_THAT(parse_error(document({R"([0,0,"exit"])"}) + "x"),
              HasSubstr("unexpected data after the end"));
  const std::string whole = document({R"([0,0,"exit"])"});
  EXPECT_THAT(parse_error(whole.substr(0, whole.size() - 3)),
              StartsWith("s.json:6:1: events[0]: unexpected end of input"));
}

}  // namespace
