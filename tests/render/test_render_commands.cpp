// run_render() and run_replay(), the command line's entry points: inputs
// told apart by content, outputs by extension, bad input as InputError.
#include <gtest/gtest.h>

#include "SvgScan.hpp"
#include "TempDir.hpp"
#include "termes/core/InputError.hpp"
#include "termes/core/PlanFile.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/render/Render.hpp"

namespace termes::render {
namespace {

const std::string kStaircase = TERMES_DATA_DIR "/schedules/staircase.json";
const std::string kTower = TERMES_DATA_DIR "/tower.txt";

std::string kind_of(const std::string& svg_path) {
  return test::XmlDoc(test::slurp(svg_path)).elements.front().attr("data-kind");
}

class RenderCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    plan_path = dir.file("tower.json");
    write_plan(planner::make_plan(HeightMap::Constant(1, 1, 3)), plan_path);
  }
  test::TempDir dir;
  std::string plan_path;
};

TEST_F(RenderCommands, TellsStructuresPlansAndSchedulesApartByContent) {
  // Names that say nothing: only the content decides.
  test::spit(dir.file("a"), test::slurp(kTower));
  test::spit(dir.file("b"), test::slurp(plan_path));
  test::spit(dir.file("c"), test::slurp(kStaircase));
  testing::internal::CaptureStdout();
  EXPECT_EQ(run_render(dir.file("a"), std::nullopt, dir.file("a.svg")), 0);
  EXPECT_EQ(run_render(dir.file("b"), std::nullopt, dir.file("b.svg")), 0);
  EXPECT_EQ(run_render(dir.file("c"), 4, dir.file("c.svg")), 0);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(kind_of(dir.file("a.svg")), "structure");
  EXPECT_EQ(kind_of(dir.file("b.svg")), "plan");
  EXPECT_EQ(kind_of(dir.file("c.svg")), "schedule");
  EXPECT_NE(out.find("rendered schedule c: 1x3 cells, blocks=3 temporary=0 step=4 of 14"),
            std::string::npos)
      << out;
}

TEST_F(RenderCommands, AtPicksTheStepAndPngGetsAPng) {
  testing::internal::CaptureStdout();
  run_render(plan_path, 3, dir.file("p.svg"));
  run_render(plan_path, 3, dir.file("p.PNG"));
  testing::internal::GetCapturedStdout();
  const test::XmlDoc doc(test::slurp(dir.file("p.svg")));
  EXPECT_EQ(doc.elements.front().attr("data-step"), "3");
  EXPECT_EQ(test::slurp(dir.file("p.PNG")).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST_F(RenderCommands, DashWritesTheSvgToStandardOutput) {
  testing::internal::CaptureStdout();
  run_render(kTower, std::nullopt, "-");
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(out.rfind("<svg ", 0), 0u);
  EXPECT_EQ(test::XmlDoc(out).with_class("block", "g").size(), 5u);
}

TEST_F(RenderCommands, BadInputIsAnInputErrorNamingTheFile) {
  auto refused = [&](const std::string& input, std::optional<int64_t> at, const std::string& output,
                     const std::string& needle) {
    try {
      run_render(input, at, output);
      ADD_FAILURE() << input << " was not refused";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused(dir.file("missing.txt"), std::nullopt, dir.file("x.svg"), "missing.txt: cannot open");
  test::spit(dir.file("garbage"), std::string("\x01\x02\xff{", 4));
  refused(dir.file("garbage"), std::nullopt, dir.file("x.svg"), "garbage:1:1");
  test::spit(dir.file("other.json"), R"({"format":"termes-other/9","x":1})");
  refused(dir.file("other.json"), std::nullopt, dir.file("x.svg"), "unsupported format");
  test::spit(dir.file("noformat.json"), R"({"rows":[1,2]})");
  refused(dir.file("noformat.json"), std::nullopt, dir.file("x.svg"), "without a \"format\"");
  test::spit(dir.file("broken.json"), R"({"format":"termes-plan/1","input":)");
  refused(dir.file("broken.json"), std::nullopt, dir.file("x.svg"), "broken.json:1:");
  refused(kTower, 2, dir.file("x.svg"), "--at needs a plan or a schedule");
  refused(plan_path, 1000, dir.file("x.svg"), "--at 1000 is outside");
  refused(kStaircase, 15, dir.file("x.svg"), "--at 15 is outside the schedule's ticks 0..14");
  refused(kTower, std::nullopt, dir.file("x.jpg"), "must end in .svg or .png");
  refused(kTower, std::nullopt, "/nonexistent-dir/x.svg", "/nonexistent-dir/x.svg: cannot write");
  refused(kTower, std::nullopt, "/nonexistent-dir/x.png", "/nonexistent-dir/x.png: cannot write");
}

TEST_F(RenderCommands, ReplayWritesTheSelfContainedPage) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(run_replay(kStaircase, dir.file("replay.html")), 0);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("replay staircase.json: ticks=14 operations=6 robots=2 events=18"),
            std::string::npos)
      << out;
  const std::string page = test::slurp(dir.file("replay.html"));
  EXPECT_NE(page.find("id=\"play\""), std::string::npos);
  EXPECT_NE(page.find("<title>staircase.json - termes replay</title>"), std::string::npos);
  EXPECT_THROW(run_replay(kTower, dir.file("r.html")), InputError);  // not a schedule
  EXPECT_THROW(run_replay(kStaircase, "/nonexistent-dir/r.html"), InputError);
}

}  // namespace
}  // namespace termes::render
