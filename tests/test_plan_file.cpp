// termes-plan/1 files: format_plan and parse_plan must round-trip every
// plan the planner makes, and every structural error in a hand-edited or
// hostile file must be an InputError naming the source and the field path.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/Matrices.hpp"
#include "termes/core/InputError.hpp"
#include "termes/core/PlanFile.hpp"
#include "termes/core/RandomStructure.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/TreeKind.hpp"
#include "termes/sim/PlanChecker.hpp"

namespace {

using termes::Action;
using termes::HeightMap;
using termes::InputError;
using termes::Op;
using termes::Plan;
using ::testing::HasSubstr;
using ::testing::StartsWith;

using termes::test::matrix;

std::vector<HeightMap> structures() {
  return {
      matrix(1, 1, {1}),
      matrix(1, 2, {1, 2}),
      matrix(3, 3, {3, 3, 3, 3, 3, 3, 3, 3, 3}),
      matrix(2, 3, {0, 3, 0, 1, 0, 2}),
      termes::random_structure(4, 5, 4, 0.3, 7),
  };
}

void expect_same_plan(const Plan& a, const Plan& b) {
  EXPECT_EQ(a.tree, b.tree);
  EXPECT_EQ(a.input.rows(), b.input.rows());
  EXPECT_EQ(a.input.cols(), b.input.cols());
  EXPECT_EQ(a.input, b.input);
  EXPECT_EQ(a.workspace.rows, b.workspace.rows);
  EXPECT_EQ(a.workspace.cols, b.workspace.cols);
  EXPECT_EQ(a.row_offset, b.row_offset);
  EXPECT_EQ(a.col_offset, b.col_offset);
  EXPECT_EQ(a.parent, b.parent);
  ASSERT_EQ(a.initial.has_value(), b.initial.has_value());
  if (a.initial) {
    EXPECT_EQ(*a.initial, *b.initial);
  }
  EXPECT_EQ(a.lower_bound, b.lower_bound);
  ASSERT_EQ(a.actions.size(), b.actions.size());
  for (size_t i = 0; i < a.actions.size(); ++i) {
    const Action &x = a.actions[i], &y = b.actions[i];
    ASSERT_EQ(x.op, y.op) << "action " << i;
    ASSERT_EQ(x.cell, y.cell) << "action " << i;
    ASSERT_EQ(x.has_route(), y.has_route()) << "action " << i;
    if (x.has_route()) {
      const auto rx = a.route(x), ry = b.route(y);
      ASSERT_EQ(std::vector<int32_t>(rx.begin(), rx.end()),
                std::vector<int32_t>(ry.begin(), ry.end()))
          << "route of action " << i;
    }
  }
}

TEST(PlanFile, RoundTripsEveryTreeKind) {
  for (const HeightMap& s : structures()) {
    for (const auto kind : termes::planner::all_tree_kinds()) {
      SCOPED_TRACE(std::string(termes::planner::tree_name(kind)) + " on a " +
                   std::to_string(s.rows()) + "x" + std::to_string(s.cols()) + " structure");
      const Plan plan = termes::planner::make_plan(s, {.tree = kind});
      ASSERT_FALSE(plan.actions.empty());
      const std::string text = termes::format_plan(plan);
      const Plan back = termes::parse_plan(text, "round-trip.json");
      expect_same_plan(plan, back);
      EXPECT_EQ(termes::format_plan(back), text);  // formatting is canonical
      EXPECT_EQ(back.adds(), plan.adds());
      EXPECT_EQ(back.removes(), plan.removes());
    }
  }
}

TEST(PlanFile, TbtPlansCarryExplicitRoutesThroughTheFile) {
  const Plan plan = termes::planner::make_plan(matrix(3, 3, {1, 2, 1, 2, 3, 2, 1, 2, 1}),
                                               {termes::planner::TreeKind::Tbt});
  int64_t routed = 0, long_routes = 0;
  for (const Action& a : plan.actions) {
    routed += a.has_route();
    long_routes += a.route_length >= 2;
  }
  ASSERT_EQ(routed, plan.operations());
  ASSERT_GT(long_routes, 0);
  const Plan back = termes::parse_plan(termes::format_plan(plan), "tbt.json");
  expect_same_plan(plan, back);
  EXPECT_EQ(back.route_cells, plan.route_cells);
  EXPECT_TRUE(termes::sim::check_plan(back).ok());
}

TEST(PlanFile, RoundTripsInitialStateAndEmptyExplicitRoute) {
  Plan plan;
  plan.tree = "hand";
  plan.input = matrix(1, 2, {1, 0});
  plan.workspace = termes::Grid{2, 3};
  plan.row_offset = 1;
  plan.col_offset = 1;
  plan.parent = {-1, -1, -1, -1, -1, -1};
  plan.initial = matrix(2, 3, {0, 0, 0, 0, 0, 1});
  plan.add_routed(Op::Remove, 5, {});                    // empty route: stand outside
  plan.add_routed(Op::Add, 4, std::vector<int32_t>{3});  // from (1, 0)
  Action implicit;
  implicit.op = Op::Add;
  implicit.cell = 0;
  plan.actions.push_back(implicit);
  plan.lower_bound = 1;

  const std::string text = termes::format_plan(plan);
  EXPECT_THAT(text, HasSubstr("\"initial\":"));
  const Plan back = termes::parse_plan(text, "initial.json");
  expect_same_plan(plan, back);
  ASSERT_TRUE(back.actions[0].has_route());
  EXPECT_EQ(back.actions[0].route_length, 0);
  EXPECT_FALSE(back.actions[2].has_route());
}

TEST(PlanFile, WriteThenReadThroughAFile) {
  const Plan plan =
      termes::planner::make_plan(matrix(2, 2, {1, 2, 2, 1}), {termes::planner::TreeKind::Rmst});
  const auto path = std::filesystem::temp_directory_path() / "termes_plan_file_write_read.json";
  termes::write_plan(plan, path.string());
  const Plan back = termes::read_plan(path.string());
  std::filesystem::remove(path);
  expect_same_plan(plan, back);
}

TEST(PlanFile, ReadingAMissingFileNamesThePath) {
  const std::string path = "/nonexistent-termes-dir/plan.json";
  try {
    termes::read_plan(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith(path + ": cannot open"));
  }
}

// ---------------------------------------------------------------------------
// Malformed plans. kBase is the tbt plan of the 1x2 structure "1 2", exactly
// as format_plan writes it; each test breaks one thing.

constexpr std::string_view kBase = R"({"format":"termes-plan/1","tree":"tbt",
"input":{"rows":1,"cols":2,"heights":[[1,2]]},
"workspace":{"rows":3,"cols":3,"row_offset":1,"col_offset":0},
"parent":[-1,-1,-1,
  0,1,2,
  3,4,5],
"actions":[
["+",1,1,[[0,0],[1,0]]],
["+",1,0,[[0,0]]],
["+",1,1,[[0,0],[1,0]]],
["-",1,0,[[0,0]]],
["+",1,0,[[0,0]]]],
"stats":{"adds":4,"removes":1,"operations":5,"lower_bound":3}}
)";

/// kBase with the first occurrence of `from` replaced by `to`.
std::string base_with(std::string_view from, std::string_view to) {
  std::string text(kBase);
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: \"" << from << "\" is not in the base plan";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string parse_error(std::string_view text) {
  try {
    termes::parse_plan(text, "p.json");
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected InputError";
  return {};
}

TEST(PlanFileErrors, BaseIsValidAndLegal) {
  const Plan plan = termes::parse_plan(kBase, "p.json");
  EXPECT_EQ(plan.tree, "tbt");
  EXPECT_EQ(plan.operations(), 5);
  EXPECT_EQ(plan.lower_bound, 3);
  const Plan made =
      termes::planner::make_plan(matrix(1, 2, {1, 2}), {termes::planner::TreeKind::Tbt});
  EXPECT_EQ(termes::format_plan(made), kBase);  // kBase really is what the writer produces
  EXPECT_TRUE(termes::sim::check_plan(plan).ok());
}

TEST(PlanFileErrors, UnknownKeysAreSkipped) {
  const Plan plan = termes::parse_plan(
      base_with(R"("tree":"tbt",)", R"("tree":"tbt","comment":{"a":[1,2.5,"x",true,false,null]},)"),
      "p.json");
  EXPECT_EQ(plan.operations(), 5);
}

TEST(PlanFileErrors, WrongFormatTag) {
  const std::string msg = parse_error(base_with("termes-plan/1", "termes-plan/2"));
  EXPECT_THAT(msg, StartsWith("p.json:1:"));
  EXPECT_THAT(msg, HasSubstr("format: unsupported format \"termes-plan/2\""));
}

TEST(PlanFileErrors, MissingFormat) {
  const std::string msg = parse_error(base_with(R"("format":"termes-plan/1",)", ""));
  EXPECT_THAT(msg, StartsWith("p.json: "));
  EXPECT_THAT(msg, HasSubstr("missing required field \"format\""));
}

TEST(PlanFileErrors, MissingWorkspace) {
  const std::string msg = parse_error(
      base_with(R"("workspace":{"rows":3,"cols":3,"row_offset":1,"col_offset":0},)", ""));
  EXPECT_THAT(msg, HasSubstr("missing required field \"workspace.rows\""));
}

TEST(PlanFileErrors, MissingWorkspaceOffset) {
  const std::string msg = parse_error(base_with(R"(,"col_offset":0)", ""));
  EXPECT_THAT(msg, HasSubstr("missing required field \"workspace.col_offset\""));
}

TEST(PlanFileErrors, MissingInputHeights) {
  const std::string msg = parse_error(base_with(R"(,"heights":[[1,2]])", ""));
  EXPECT_THAT(msg, HasSubstr("missing required field \"input.heights\""));
}

TEST(PlanFileErrors, MissingParent) {
  const std::string msg = parse_error(base_with("\"parent\":[-1,-1,-1,\n  0,1,2,\n  3,4,5],", ""));
  EXPECT_THAT(msg, HasSubstr("missing required field \"parent\""));
}

TEST(PlanFileErrors, MissingActions) {
  std::string text(kBase);
  const size_t begin = text.find("\"actions\"");
  const size_t end = text.find("\"stats\"");
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  text.erase(begin, end - begin);
  // Without actions, the stats block would disagree too; the missing field is reported first.
  const std::string msg = parse_error(text);
  EXPECT_THAT(msg, HasSubstr("missing required field \"actions\""));
}

TEST(PlanFileErrors, WorkspaceRowsOfWrongType) {
  const std::string msg = parse_error(
      base_with(R"("rows":3,"cols":3,"row_offset")", R"("rows":"3","cols":3,"row_offset")"));
  EXPECT_THAT(msg, StartsWith("p.json:3:"));
  EXPECT_THAT(msg, HasSubstr("workspace.rows: expected an integer"));
}

TEST(PlanFileErrors, WorkspaceRowsFraction) {
  const std::string msg = parse_error(
      base_with(R"("rows":3,"cols":3,"row_offset")", R"("rows":3.5,"cols":3,"row_offset")"));
  EXPECT_THAT(msg, HasSubstr("workspace.rows: expected an integer, not a fraction"));
}

TEST(PlanFileErrors, WorkspaceRowsOutOfRange) {
  const std::string msg = parse_error(
      base_with(R"("rows":3,"cols":3,"row_offset")", R"("rows":0,"cols":3,"row_offset")"));
  EXPECT_THAT(msg, HasSubstr("workspace.rows: 0 is outside [1, "));
}

TEST(PlanFileErrors, TreeOfWrongType) {
  const std::string msg = parse_error(base_with(R"("tree":"tbt")", R"("tree":5)"));
  EXPECT_THAT(msg, StartsWith("p.json:1:"));
  EXPECT_THAT(msg, HasSubstr("tree: expected a string"));
}

TEST(PlanFileErrors, TreeNamesArePlain) {
  // The writer puts the name in the file as it is, so a name that would need
  // escaping could not round-trip (found by fuzz_plan); it is refused.
  for (const char* name : {R"("tree":"rm\\st")", R"("tree":"a\"b")", R"("tree":"two words")"}) {
    const std::string msg = parse_error(base_with(R"("tree":"tbt")", name));
    EXPECT_THAT(msg, StartsWith("p.json:1:")) << name;
    EXPECT_THAT(msg, HasSubstr("tree: a name of at most 64 letters, digits and . _ + -")) << name;
  }
  const std::string long_name = "\"tree\":\"" + std::string(65, 'x') + "\"";
  EXPECT_THAT(parse_error(base_with(R"("tree":"tbt")", long_name)), HasSubstr("tree: a name"));
  EXPECT_NO_THROW(
      termes::parse_plan(base_with(R"("tree":"tbt")", R"("tree":"rmst-reconfig")"), "p.json"));
}

TEST(PlanFileErrors, HeightOfWrongTypeNamesTheElement) {
  const std::string msg = parse_error(base_with("[[1,2]]", "[[1,\"2\"]]"));
  EXPECT_THAT(msg, StartsWith("p.json:2:"));
  EXPECT_THAT(msg, HasSubstr("input.heights[0][1]: expected an integer"));
}

TEST(PlanFileErrors, NegativeHeightInInput) {
  const std::string msg = parse_error(base_with("[[1,2]]", "[[1,-2]]"));
  EXPECT_THAT(msg, HasSubstr("input.heights[0][1]: -2 is outside [0, 1000]"));
}

TEST(PlanFileErrors, InputRowsDisagreeingWithHeights) {
  const std::string msg = parse_error(base_with(R"("input":{"rows":1)", R"("input":{"rows":2)"));
  EXPECT_THAT(msg, HasSubstr("input.rows: 2 but heights has 1 rows"));
}

TEST(PlanFileErrors, ActionsOfWrongType) {
  const std::string msg = parse_error(base_with("\"actions\":[", "\"actions\":{"));
  EXPECT_THAT(msg, HasSubstr("actions: expected an array"));
}

TEST(PlanFileErrors, ActionRowOfWrongType) {
  const std::string msg =
      parse_error(base_with(R"(["+",1,0,[[0,0]]],)", R"(["+","1",0,[[0,0]]],)"));
  EXPECT_THAT(msg, StartsWith("p.json:9:6: "));
  EXPECT_THAT(msg, HasSubstr("actions[1][1]: expected an integer"));
}

TEST(PlanFileErrors, ActionCellOutsideTheWorkspace) {
  const std::string msg = parse_error(base_with(R"(["+",1,0,[[0,0]]],)", R"(["+",1,3,[[0,0]]],)"));
  EXPECT_THAT(msg, StartsWith("p.json: "));
  EXPECT_THAT(msg, HasSubstr("actions[1]: cell (1, 3) is outside the 3x3 workspace"));
}

TEST(PlanFileErrors, RouteCellOutsideTheWorkspace) {
  const std::string msg = parse_error(base_with(R"(["+",1,0,[[0,0]]],)", R"(["+",1,0,[[3,0]]],)"));
  EXPECT_THAT(msg, HasSubstr("actions: route cell (3, 0) is outside the 3x3 workspace"));
}

TEST(PlanFileErrors, RouteStepOfWrongShape) {
  const std::string msg =
      parse_error(base_with(R"(["+",1,0,[[0,0]]],)", R"(["+",1,0,[[0,0,0]]],)"));
  EXPECT_THAT(msg, HasSubstr("actions[1][3][0][2]: expected [row, col]"));
}

TEST(PlanFileErrors, ActionWithTooManyElements) {
  const std::string msg =
      parse_error(base_with(R"(["+",1,0,[[0,0]]],)", R"(["+",1,0,[[0,0]],"carry",1],)"));
  EXPECT_THAT(msg, HasSubstr("actions[1]"));
  EXPECT_THAT(msg, HasSubstr("too many elements"));
}

TEST(PlanFileErrors, ActionWithAnUnknownFlag) {
  const std::string msg =
      parse_error(base_with(R"(["+",1,0,[[0,0]]],)", R"(["+",1,0,[[0,0]],"fly"],)"));
  EXPECT_THAT(msg, HasSubstr("actions[1][4]"));
  EXPECT_THAT(msg, HasSubstr("expected \"carry\""));
}

TEST(PlanFileErrors, ActionMissingColumn) {
  const std::string msg = parse_error(base_with(R"(["+",1,0,[[0,0]]],)", R"(["+",1],)"));
  EXPECT_THAT(msg, HasSubstr("actions[1]"));
  EXPECT_THAT(msg, HasSubstr("missing column"));
}

TEST(PlanFileErrors, UnknownOp) {
  const std::string msg = parse_error(base_with(R"(["+",1,0,[[0,0]]],)", R"(["*",1,0,[[0,0]]],)"));
  EXPECT_THAT(msg, StartsWith("p.json:9:5: "));
  EXPECT_THAT(msg, HasSubstr("actions[1][0]: unknown op \"*\""));
}

TEST(PlanFileErrors, StatsOperationsDisagreeWithActions) {
  const std::string msg = parse_error(base_with(R"("operations":5)", R"("operations":6)"));
  EXPECT_THAT(msg, StartsWith("p.json: "));
  EXPECT_THAT(msg, HasSubstr("stats.operations: 6 but the plan has 5 actions"));
}

TEST(PlanFileErrors, DroppedActionLineMakesStatsDisagree) {
  const std::string msg = parse_error(base_with("[\"-\",1,0,[[0,0]]],\n", ""));
  EXPECT_THAT(msg, HasSubstr("stats.removes: 1 but the plan has 0 removes"));
}

TEST(PlanFileErrors, StatsAddsDisagreeWithActions) {
  const std::string msg = parse_error(base_with(R"("adds":4)", R"("adds":5)"));
  EXPECT_THAT(msg, HasSubstr("stats.adds: 5 but the plan has 4 adds"));
}

TEST(PlanFileErrors, ParentArrayTooShort) {
  const std::string msg = parse_error(base_with("3,4,5]", "3,4]"));
  EXPECT_THAT(msg, StartsWith("p.json: "));
  EXPECT_THAT(msg, HasSubstr("parent: 8 entries, expected rows*cols = 9"));
}

TEST(PlanFileErrors, ParentArrayTooLong) {
  const std::string msg = parse_error(base_with("3,4,5]", "3,4,5,6]"));
  EXPECT_THAT(msg, HasSubstr("parent: 10 entries, expected rows*cols = 9"));
}

TEST(PlanFileErrors, ParentEntryOutsideTheWorkspace) {
  const std::string msg = parse_error(base_with("3,4,5]", "3,4,9]"));
  EXPECT_THAT(msg, HasSubstr("parent[8]: outside the workspace"));
}

TEST(PlanFileErrors, ParentEntryBelowReservoir) {
  const std::string msg = parse_error(base_with("3,4,5]", "3,4,-2]"));
  EXPECT_THAT(msg, StartsWith("p.json:6:"));
  EXPECT_THAT(msg, HasSubstr("parent[8]: -2 is outside [-1, "));
}

TEST(PlanFileErrors, InitialOfWrongSize) {
  const std::string msg =
      parse_error(base_with("\"parent\":", "\"initial\":[[0,0],[0,0]],\n\"parent\":"));
  EXPECT_THAT(msg, HasSubstr("initial: 2x2, expected the 3x3 workspace"));
}

TEST(PlanFileErrors, InputDoesNotFitTheWorkspace) {
  const std::string msg = parse_error(base_with(R"("col_offset":0)", R"("col_offset":2)"));
  EXPECT_THAT(msg, HasSubstr("workspace: the input does not fit"));
}

TEST(PlanFileErrors, TruncatedInsideTheActions) {
  std::string text(kBase);
  text.resize(text.find("[\"+\",1,0"));  // ends right after the first action line, on line 9
  const std::string msg = parse_error(text);
  EXPECT_THAT(msg, StartsWith("p.json:9:1: "));
  EXPECT_THAT(msg, HasSubstr("actions[1]: unexpected end of input"));
}

TEST(PlanFileErrors, EveryTruncationIsAnInputError) {
  // Every proper prefix that stops before the final '}' is incomplete JSON.
  const size_t last = std::string_view(kBase).rfind('}');
  for (size_t n = 0; n < last; ++n) {
    const std::string_view prefix = kBase.substr(0, n);
    try {
      termes::parse_plan(prefix, "p.json");
      ADD_FAILURE() << "prefix of " << n << " bytes parsed";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), StartsWith("p.json")) << n;
    }
  }
}

TEST(PlanFileErrors, EmptyDocument) {
  EXPECT_THAT(parse_error(""), HasSubstr("unexpected end of input"));
}

TEST(PlanFileErrors, TrailingData) {
  const std::string msg = parse_error(std::string(kBase) + "{}");
  EXPECT_THAT(msg, StartsWith("p.json:14:1: "));
  EXPECT_THAT(msg, HasSubstr("unexpected data after the end"));
}

TEST(PlanFileErrors, DeeplyNestedGarbageAsTheDocument) {
  const std::string msg = parse_error(std::string(10000, '['));
  EXPECT_THAT(msg, StartsWith("p.json:1:1: "));
  EXPECT_THAT(msg, HasSubstr("expected an object"));
}

TEST(PlanFileErrors, DeeplyNestedGarbageUnderAnUnknownKey) {
  // Skipping an unknown value must not recurse 10000 deep.
  const std::string msg =
      parse_error(R"({"format":"termes-plan/1","junk":)" + std::string(10000, '['));
  EXPECT_THAT(msg, StartsWith("p.json:1:"));
  EXPECT_THAT(msg, HasSubstr("junk"));
  EXPECT_THAT(msg, HasSubstr("nested too deeply"));
}

TEST(PlanFileErrors, DeeplyNestedGarbageInActionsAndHeights) {
  EXPECT_THAT(parse_error(base_with("\"actions\":[", "\"actions\":[" + std::string(10000, '['))),
              HasSubstr("actions[0]"));
  EXPECT_THAT(parse_error(base_with("\"heights\":", "\"heights\":" + std::string(10000, '['))),
              HasSubstr("input.heights[0]"));
}

TEST(PlanFileErrors, BinaryGarbage) {
  const std::string msg = parse_error(std::string("\x00\xff\x01", 3));
  EXPECT_THAT(msg, StartsWith("p.json:1:1: "));
}

TEST(PlanFileErrors, ControlCharacterInAString) {
  const std::string msg = parse_error(base_with(R"("tree":"tbt")", "\"tree\":\"t\x01\""));
  EXPECT_THAT(msg, HasSubstr("tree: control character in a string"));
}

TEST(PlanFileErrors, MessagesAreOneLine) {
  for (const std::string& bad :
       {base_with("termes-plan/1", "x"), base_with("3,4,5]", "3,4]"),
        std::string(kBase.substr(0, 200)), base_with(R"("operations":5)", R"("operations":6)")}) {
    const std::string msg = parse_error(bad);
    EXPECT_FALSE(msg.empty());
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

}  // namespace
