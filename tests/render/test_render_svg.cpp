// Golden-structure tests of render_svg(): which elements the picture holds,
// where, and in which order. Not pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "Expect.hpp"
#include "SvgScan.hpp"
#include "support/Matrices.hpp"
#include "termes/core/InputError.hpp"
#include "termes/core/ScheduleFile.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/render/Render.hpp"

namespace termes::render {
namespace {

using test::matrix;
using test::XmlDoc;
using test::XmlElement;

constexpr double kCos30 = 0.86602540378443865;

RenderOptions all_blocks() {
  RenderOptions o;
  o.cull_hidden = false;
  return o;
}

std::vector<const XmlElement*> blocks(const XmlDoc& doc) { return doc.with_class("block", "g"); }

const XmlElement& face(const XmlDoc& doc, const XmlElement& block, std::string_view cls) {
  for (const XmlElement* e : doc.children(block))
    if (e->is(cls)) return *e;
  throw std::runtime_error("block without a " + std::string(cls) + " face");
}

const XmlElement* title(const XmlDoc& doc) {
  const auto t = doc.with_class("title", "text");
  return t.empty() ? nullptr : t.front();
}

TEST(RenderSvg, LoneTowerOfThreeIsThreeCubesFromTheGroundUp) {
  const XmlDoc doc(render_svg(scene_from_structure(matrix({{3}}), "tower3.txt")));
  const auto b = blocks(doc);
  ASSERT_EQ(b.size(), 3u);
  double last_top_y = 1e18, first_x = 0;
  for (int z = 0; z < 3; ++z) {
    const XmlElement& cube = *b[static_cast<size_t>(z)];
    EXPECT_EQ(cube.integer("data-r"), 0);
    EXPECT_EQ(cube.integer("data-c"), 0);
    EXPECT_EQ(cube.integer("data-z"), z);  // drawn bottom first
    EXPECT_TRUE(cube.is("goal"));
    ASSERT_EQ(doc.children(cube).size(), 3u);  // top, left and right faces
    const auto top = test::polygon_points(face(doc, cube, "top"));
    ASSERT_EQ(top.size(), 4u);
    const test::Point c = test::centroid(top);
    if (z == 0) first_x = c.x;
    EXPECT_NEAR(c.x, first_x, 0.02);  // straight up
    EXPECT_LT(c.y, last_top_y);       // each one higher on the page
    last_top_y = c.y;
    // The three faces are shaded differently.
    std::set<std::string> fills;
    for (const XmlElement* f : doc.children(cube)) fills.insert(f->attr("fill"));
    EXPECT_EQ(fills.size(), 3u);
  }
  EXPECT_TRUE(doc.with_class("ramp", "g").empty());
  ASSERT_NE(title(doc), nullptr);
  EXPECT_NE(title(doc)->text.find("tower3.txt: structure 1x1, 3 blocks, tallest 3"),
            std::string::npos);
}

TEST(RenderSvg, CubesSitOnTheIsometricGridBackToFront) {
  const HeightMap h = matrix({{1, 2, 0}, {3, 0, 1}, {2, 2, 2}});
  const XmlDoc doc(render_svg(scene_from_structure(h, "s.txt"), all_blocks()));
  const auto b = blocks(doc);
  ASSERT_EQ(static_cast<int64_t>(b.size()), sum_of_heights(h));
  // The unit: a top face is a diamond one unit tall.
  const auto top00 = test::polygon_points(face(doc, *b[0], "top"));
  double y_min = 1e18, y_max = -1e18;
  for (const auto& p : top00) y_min = std::min(y_min, p.y), y_max = std::max(y_max, p.y);
  const double u = y_max - y_min;
  ASSERT_GT(u, 0);
  const test::Point origin = test::centroid(top00);  // cube (0, 0, 0)
  int last_diagonal = -1, last_r = -1, last_c = -1, last_z = -1;
  std::vector<int32_t> seen(9, 0);
  for (const XmlElement* cube : b) {
    const int r = cube->integer("data-r"), c = cube->integer("data-c"), z = cube->integer("data-z");
    // Painter's order: diagonals r + c from the back, each column bottom up.
    EXPECT_GE(r + c, last_diagonal);
    if (r == last_r && c == last_c) {
      EXPECT_EQ(z, last_z + 1);
    } else {
      EXPECT_EQ(z, 0);
    }
    last_diagonal = r + c, last_r = r, last_c = c, last_z = z;
    ++seen[static_cast<size_t>(r * 3 + c)];
    const test::Point p = test::centroid(test::polygon_points(face(doc, *cube, "top")));
    EXPECT_NEAR(p.x - origin.x, (c - r) * kCos30 * u, 0.05) << r << "," << c << "," << z;
    EXPECT_NEAR(p.y - origin.y, (r + c) * 0.5 * u - z * u, 0.05) << r << "," << c << "," << z;
  }
  for (int i = 0; i < 9; ++i) EXPECT_EQ(seen[static_cast<size_t>(i)], h.data()[i]);
}

TEST(RenderSvg, CullingLeavesOutExactlyTheCubesTheirNeighboursHide) {
  const HeightMap cube = HeightMap::Constant(3, 3, 3);
  const Scene scene = scene_from_structure(cube, "cube");
  EXPECT_EQ(blocks(XmlDoc(render_svg(scene, all_blocks()))).size(), 27u);
  const XmlDoc culled(render_svg(scene));
  const auto b = blocks(culled);
  EXPECT_EQ(b.size(), 27u - 8u);  // (r, c, z) with r, c, z < 2 are covered on all sides
  for (const XmlElement* e : b)
    EXPECT_FALSE(e->integer("data-r") < 2 && e->integer("data-c") < 2 && e->integer("data-z") < 2);
}

Plan tower_plan(int32_t height) { return planner::make_plan(matrix({{height}})); }

TEST(RenderSvg, PlanPartWayShowsItsTemporaryBlocksInTheRampColour) {
  const Plan plan = tower_plan(4);
  const HeightMap goal = plan.target();
  int64_t most = 0;
  std::string ramp_top, goal_top;
  for (int64_t step = 0; step <= plan.operations(); ++step) {
    const HeightMap h = test::plan_heights(plan, step);
    const int64_t temporary = test::temporaries(h, goal);
    const XmlDoc doc(render_svg(scene_from_plan(plan, step, "tower4.json"), all_blocks()));
    const auto ramp = doc.with_class("ramp", "g");
    const auto goal_blocks = doc.with_class("goal", "g");
    ASSERT_EQ(static_cast<int64_t>(ramp.size()), temporary) << "step " << step;
    EXPECT_EQ(static_cast<int64_t>(goal_blocks.size()), sum_of_heights(h.cwiseMin(goal)));
    for (const XmlElement* e : ramp) {
      // A ramp block stands above its cell's goal height.
      EXPECT_GE(e->integer("data-z"), goal(e->integer("data-r"), e->integer("data-c")));
      if (ramp_top.empty()) ramp_top = face(doc, *e, "top").attr("fill");
      EXPECT_EQ(face(doc, *e, "top").attr("fill"), ramp_top);
    }
    for (const XmlElement* e : goal_blocks) {
      if (goal_top.empty()) goal_top = face(doc, *e, "top").attr("fill");
      EXPECT_EQ(face(doc, *e, "top").attr("fill"), goal_top);
    }
    most = std::max(most, temporary);
    ASSERT_NE(title(doc), nullptr);
    EXPECT_NE(title(doc)->text.find("step " + std::to_string(step) + " of " +
                                    std::to_string(plan.operations()) + ": operations so far " +
                                    std::to_string(step)),
              std::string::npos)
        << title(doc)->text;
  }
  EXPECT_GE(most, 3);  // a tower of 4 needs a ramp 3..1 at some point
  EXPECT_NE(ramp_top, goal_top);
  // The legend names both colours.
  const XmlDoc doc(render_svg(scene_from_plan(plan, 5, "tower4.json")));
  std::set<std::string> items;
  for (const XmlElement* e : doc.with_class("legend-item")) items.insert(e->attr("data-item"));
  for (const char* item : {"goal", "ramp", "tree-edge", "tree-stub", "robot"})
    EXPECT_TRUE(items.count(item)) << item;
  for (const XmlElement* e : doc.with_class("legend-item"))
    if (e->attr("data-item") == "ramp") {
      EXPECT_EQ(doc.children(*e).front()->attr("fill"), ramp_top);
    }
}

TEST(RenderSvg, TopDownViewHasOneTreeEdgePerParentAndAStubPerEdgeToS) {
  const Plan plan = planner::make_plan(read_structure(TERMES_DATA_DIR "/stepped_pyramid.txt"));
  const XmlDoc doc(render_svg(scene_from_plan(plan, std::nullopt, "pyramid.json")));
  const Grid& g = plan.workspace;
  std::vector<const XmlElement*> cell(static_cast<size_t>(g.cells()), nullptr);
  for (const XmlElement* e : doc.with_class("cell", "rect"))
    cell[static_cast<size_t>(g.index(e->integer("data-r"), e->integer("data-c")))] = e;
  for (const XmlElement* e : cell) ASSERT_NE(e, nullptr);
  auto centre = [&](int32_t i) {
    const XmlElement& e = *cell[static_cast<size_t>(i)];
    return test::Point{e.num("x") + e.num("width") / 2, e.num("y") + e.num("height") / 2};
  };
  const auto edges = doc.with_class("tree-edge", "line");
  const auto stubs = doc.with_class("tree-stub", "line");
  const auto to_s = std::count(plan.parent.begin(), plan.parent.end(), kReservoir);
  EXPECT_EQ(static_cast<int64_t>(edges.size()), g.cells() - to_s);
  EXPECT_EQ(static_cast<int64_t>(stubs.size()), to_s);
  for (const XmlElement* e : edges) {
    const int32_t from = e->integer("data-from"), to = e->integer("data-to");
    EXPECT_EQ(plan.parent[static_cast<size_t>(from)], to);
    EXPECT_NEAR(e->num("x1"), centre(from).x, 0.02);
    EXPECT_NEAR(e->num("y1"), centre(from).y, 0.02);
    EXPECT_NEAR(e->num("x2"), centre(to).x, 0.02);
    EXPECT_NEAR(e->num("y2"), centre(to).y, 0.02);
  }
  // Stubs start at a boundary cell whose parent is S and end off the grid.
  const XmlElement& first = *cell.front();
  const XmlElement& last = *cell.back();
  const double x0 = first.num("x"), y0 = first.num("y");
  const double x1 = last.num("x") + last.num("width"), y1 = last.num("y") + last.num("height");
  for (const XmlElement* e : stubs) {
    const int32_t c = e->integer("data-cell");
    EXPECT_EQ(plan.parent[static_cast<size_t>(c)], kReservoir);
    EXPECT_TRUE(g.is_boundary(c));
    EXPECT_NEAR(e->num("x1"), centre(c).x, 0.02);
    EXPECT_NEAR(e->num("y1"), centre(c).y, 0.02);
    const double x = e->num("x2"), y = e->num("y2");
    EXPECT_TRUE(x < x0 || x > x1 || y < y0 || y > y1) << "stub of cell " << c;
  }
  // Heights are written on the cells.
  int labelled = 0;
  for (const XmlElement* e : doc.with_class("height-label", "text")) ++labelled, (void)e;
  EXPECT_EQ(labelled, (plan.target().array() > 0).count());
  // The input region is outlined on the workspace.
  EXPECT_EQ(doc.with_class("input-outline", "rect").size(), 1u);
  // Without the tree option there is none.
  RenderOptions no_tree;
  no_tree.tree = false;
  EXPECT_TRUE(
      XmlDoc(render_svg(scene_from_plan(plan, 0, "p"), no_tree)).with_class("tree-edge").empty());
}

TEST(RenderSvg, PlanRobotStandsWhereItDidItsLastAction) {
  const Plan plan = tower_plan(3);
  const Grid& g = plan.workspace;
  EXPECT_TRUE(XmlDoc(render_svg(scene_from_plan(plan, 0, "p"))).with_class("robot", "g").empty());
  for (int64_t step = 1; step <= plan.operations(); ++step) {
    const Action& a = plan.actions[static_cast<size_t>(step - 1)];
    const XmlDoc doc(render_svg(scene_from_plan(plan, step, "p")));
    const auto robots = doc.with_class("robot", "g");
    ASSERT_EQ(robots.size(), 1u);
    const XmlElement& robot = *robots.front();
    EXPECT_EQ(robot.integer("data-carrying"), a.op == Op::Remove ? 1 : 0);
    int32_t stand = a.has_route() ? (plan.route(a).empty() ? kReservoir : plan.route(a).back())
                                  : plan.parent[static_cast<size_t>(a.cell)];
    if (stand == kReservoir) {
      // Outside, on the square next to the boundary cell it acted on.
      EXPECT_EQ(robot.attr("data-place"), "outside");
      const int r = robot.integer("data-r"), c = robot.integer("data-c");
      EXPECT_FALSE(g.contains(r, c));
      EXPECT_EQ(std::abs(r - g.row(a.cell)) + std::abs(c - g.col(a.cell)), 1);
    } else {
      EXPECT_EQ(robot.attr("data-place"), "cell");
      EXPECT_EQ(robot.integer("data-r"), g.row(stand));
      EXPECT_EQ(robot.integer("data-c"), g.col(stand));
    }
    // The last operation's cell is marked.
    const auto mark = doc.with_class("last-action", "rect");
    ASSERT_EQ(mark.size(), 1u);
    EXPECT_EQ(g.index(mark[0]->integer("data-r"), mark[0]->integer("data-c")), a.cell);
  }
}

// Robot glyph centre in the top-down view.
test::Point robot_centre(const XmlDoc& doc, const XmlElement& robot) {
  for (const XmlElement* e : doc.children(robot))
    if (e->name == "circle") return {e->num("cx"), e->num("cy")};
  throw std::runtime_error("robot without a circle");
}

void expect_schedule_scene(const Schedule& s, int64_t tick, const std::string& what) {
  SCOPED_TRACE(what + " at tick " + std::to_string(tick));
  const test::ScheduleState want = test::schedule_state(s, tick);
  const XmlDoc doc(render_svg(scene_from_schedule(s, tick, what), all_blocks()));
  const Grid& g = s.workspace;
  std::vector<const XmlElement*> cell(static_cast<size_t>(g.cells()), nullptr);
  for (const XmlElement* e : doc.with_class("cell", "rect")) {
    const int32_t i = g.index(e->integer("data-r"), e->integer("data-c"));
    cell[static_cast<size_t>(i)] = e;
    EXPECT_EQ(e->integer("data-h"), want.heights.data()[i]);
    EXPECT_EQ(e->integer("data-target"), s.target.data()[i]);
  }
  EXPECT_EQ(static_cast<int64_t>(doc.with_class("ramp", "g").size()),
            test::temporaries(want.heights, s.target));
  EXPECT_EQ(static_cast<int64_t>(blocks(doc).size()), sum_of_heights(want.heights));
  const auto robots = doc.with_class("robot", "g");
  ASSERT_EQ(static_cast<int32_t>(robots.size()), s.robots);
  std::set<std::string> colours;
  int on_grid = 0;
  for (const XmlElement* robot : robots) {
    const auto k = static_cast<size_t>(robot->integer("data-robot"));
    EXPECT_EQ(robot->integer("data-carrying") == 1, want.carrying[k]) << "robot " << k;
    for (const XmlElement* e : doc.children(*robot))
      if (e->name == "circle") colours.insert(e->attr("fill"));
    if (want.cell[k] < 0) {
      EXPECT_EQ(robot->attr("data-place"), "reservoir") << "robot " << k;
      continue;
    }
    ++on_grid;
    EXPECT_EQ(robot->attr("data-place"), "cell") << "robot " << k;
    EXPECT_EQ(robot->integer("data-r"), g.row(want.cell[k]));
    EXPECT_EQ(robot->integer("data-c"), g.col(want.cell[k]));
    // Drawn inside that cell.
    const XmlElement& c = *cell[static_cast<size_t>(want.cell[k])];
    const test::Point p = robot_centre(doc, *robot);
    EXPECT_GT(p.x, c.num("x"));
    EXPECT_LT(p.x, c.num("x") + c.num("width"));
    EXPECT_GT(p.y, c.num("y"));
    EXPECT_LT(p.y, c.num("y") + c.num("height"));
  }
  EXPECT_EQ(static_cast<int32_t>(colours.size()), s.robots);  // coloured by id
  EXPECT_EQ(static_cast<int>(doc.with_class("robot-iso", "g").size()), on_grid);
  ASSERT_NE(title(doc), nullptr);
  EXPECT_NE(
      title(doc)->text.find("tick " + std::to_string(tick) + " of " + std::to_string(s.makespan) +
                            ": operations so far " + std::to_string(want.operations) + " of " +
                            std::to_string(s.operations())),
      std::string::npos)
      << title(doc)->text;
}

TEST(RenderSvg, ScheduleAtEveryTickShowsTheHeightsAndTheRobotsWhereTheyAre) {
  for (const char* name : {"staircase.json", "reconfigure.json"}) {
    const Schedule s = read_schedule(std::string(TERMES_DATA_DIR "/schedules/") + name);
    for (int64_t tick = 0; tick <= s.makespan; ++tick) expect_schedule_scene(s, tick, name);
  }
}

TEST(RenderSvg, StaircaseAtTickFourHasBothRobotsOnTheGridCarrying) {
  const Schedule s = read_schedule(TERMES_DATA_DIR "/schedules/staircase.json");
  const Scene scene = scene_from_schedule(s, 4, "staircase.json");
  ASSERT_EQ(scene.robots.size(), 2u);
  EXPECT_EQ(scene.robots[0].place, RobotPlace::Cell);
  EXPECT_EQ(scene.robots[0].col, 1);
  EXPECT_TRUE(scene.robots[0].carrying);
  EXPECT_EQ(scene.robots[1].place, RobotPlace::Cell);
  EXPECT_EQ(scene.robots[1].col, 0);
  EXPECT_TRUE(scene.robots[1].carrying);
  EXPECT_EQ(scene.heights, matrix({{1, 1, 1}}));
  // The default is the end: the target, everyone back in the reservoir.
  const Scene end = scene_from_schedule(s, std::nullopt, "staircase.json");
  EXPECT_EQ(end.heights, s.target);
  for (const RobotMark& m : end.robots) EXPECT_EQ(m.place, RobotPlace::Reservoir);
}

TEST(RenderSvg, StepsOutsideThePlanOrScheduleAreInputErrors) {
  const Plan plan = tower_plan(2);
  EXPECT_THROW(scene_from_plan(plan, -1, "p"), InputError);
  EXPECT_THROW(scene_from_plan(plan, plan.operations() + 1, "p"), InputError);
  EXPECT_NO_THROW(scene_from_plan(plan, plan.operations(), "p"));
  const Schedule s = read_schedule(TERMES_DATA_DIR "/schedules/staircase.json");
  EXPECT_THROW(scene_from_schedule(s, s.makespan + 1, "s"), InputError);
  EXPECT_THROW(scene_from_schedule(s, -1, "s"), InputError);
  // A plan that removes from an empty cell is refused, not drawn.
  Plan bad = plan;
  bad.actions.insert(bad.actions.begin(), Action{Op::Remove, bad.actions[0].cell});
  EXPECT_THROW(scene_from_plan(bad, 1, "bad"), InputError);
}

TEST(RenderSvg, ScenesPastTheSizeLimitsAreRefused) {
  const Scene big = scene_from_structure(HeightMap::Zero(1025, 1024), "big");
  EXPECT_THROW(render_svg(big), InputError);
  const Scene tall = scene_from_structure(HeightMap::Constant(40, 40, 1000), "tall");
  EXPECT_THROW(render_svg(tall, all_blocks()), InputError);  // 1.6 M cubes
  EXPECT_NO_THROW(render_svg(tall));                         // most are hidden
}

TEST(RenderSvg, TheDocumentIsWellFormedWithASizeAndAnEscapedTitle) {
  RenderOptions o;
  o.title = "a <b> & \"c\"";
  const std::string svg = render_svg(scene_from_structure(matrix({{1, 2}, {0, 3}}), "x"), o);
  const XmlDoc doc(svg);
  ASSERT_FALSE(doc.elements.empty());
  const XmlElement& root = doc.elements.front();
  EXPECT_EQ(root.name, "svg");
  EXPECT_GT(root.num("width"), 0);
  EXPECT_GT(root.num("height"), 0);
  EXPECT_EQ(root.attr("viewBox"), "0 0 " + root.attr("width") + " " + root.attr("height"));
  EXPECT_EQ(title(doc)->text, "a &lt;b&gt; &amp; &quot;c&quot;");
  // Every drawn element lies inside the picture.
  for (const XmlElement& e : doc.elements)
    if (e.name == "polygon")
      for (const test::Point& p : test::polygon_points(e)) {
        EXPECT_GE(p.x, 0);
        EXPECT_LE(p.x, root.num("width"));
        EXPECT_GE(p.y, 0);
        EXPECT_LE(p.y, root.num("height"));
      }
}

TEST(RenderSvg, RobotColoursAreDistinctAndStable) {
  std::set<std::string> seen;
  for (int32_t k = 0; k < 32; ++k) {
    const std::string c = robot_colour(k);
    EXPECT_EQ(c.size(), 7u);
    EXPECT_EQ(c[0], '#');
    seen.insert(c);
  }
  EXPECT_EQ(seen.size(), 32u);
  EXPECT_EQ(robot_colour(3), robot_colour(3));
}

}  // namespace
}  // namespace termes::render
