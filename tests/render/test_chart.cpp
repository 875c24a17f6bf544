// The benchmark plots: what the SVG says must be the numbers given, placed
// where the axes put them.
#include <gtest/gtest.h>

#include <string>

#include "SvgScan.hpp"
#include "TempDir.hpp"
#include "termes/core/InputError.hpp"
#include "termes/render/Chart.hpp"
#include "termes/render/Svg.hpp"

namespace termes::render {
namespace {

LineChart team_chart() {
  return {.title = "Makespan",
          .x_label = "robots K",
          .y_label = "ticks",
          .log2_x = true,
          .series = {{.name = "giza", .points = {{1, 900}, {2, 480}, {4, 260}}},
                     {.name = "bound", .points = {{1, 800}, {2, 400}, {4, 200}}, .dashed = true}}};
}

TEST(Chart, LineSeriesCarryTheirPointsAndDashedOnesHaveNoMarkers) {
  const test::XmlDoc doc(line_charts_svg("team", {team_chart(), team_chart()}));
  ASSERT_EQ(doc.with_class("panel", "g").size(), 2u);
  const auto series = doc.with_class("series", "path");
  ASSERT_EQ(series.size(), 4u);
  EXPECT_EQ(series[0]->attr("data-name"), "giza");
  EXPECT_EQ(series[0]->attr("data-points"), "1:900 2:480 4:260");
  EXPECT_EQ(series[1]->attr("stroke-dasharray"), "5,3");
  // Markers only on measured series: 3 points in each of the two panels.
  const auto points = doc.with_class("point", "circle");
  ASSERT_EQ(points.size(), 6u);
  // On a log2 axis 1, 2 and 4 are evenly spaced, and y grows upwards.
  const double x1 = points[0]->num("cx"), x2 = points[1]->num("cx"), x4 = points[2]->num("cx");
  EXPECT_NEAR(x2 - x1, x4 - x2, 0.2);
  EXPECT_LT(points[0]->num("cy"), points[1]->num("cy"));  // 900 is drawn above 480
}

TEST(Chart, BarsAreProportionalAndReferencesMarkOnlyGivenValues) {
  const BarChart chart{.title = "ops <&>",
                       .y_label = "operations",
                       .series = {"a", "b"},
                       .categories = {"10%", "20%"},
                       .values = {{100, 200}, {50, 400}},
                       .references = {{120, -1}, {60, 380}},
                       .reference_name = "paper"};
  const std::string svg = bar_chart_svg(chart);
  EXPECT_NE(svg.find("ops &lt;&amp;&gt;"), std::string::npos);
  const test::XmlDoc doc(svg);
  const auto bars = doc.with_class("bar", "rect");
  ASSERT_EQ(bars.size(), 4u);
  EXPECT_EQ(bars[1]->attr("data-category"), "10%");
  EXPECT_EQ(bars[1]->attr("data-series"), "b");
  EXPECT_EQ(bars[1]->attr("data-value"), "200");
  EXPECT_NEAR(bars[1]->num("height"), 2 * bars[0]->num("height"), 0.2);
  EXPECT_NEAR(bars[3]->num("height"), 8 * bars[2]->num("height"), 0.5);
  // The bars stand on one baseline.
  EXPECT_NEAR(bars[0]->num("y") + bars[0]->num("height"),
              bars[3]->num("y") + bars[3]->num("height"), 0.2);
  const auto refs = doc.with_class("reference", "line");
  ASSERT_EQ(refs.size(), 3u);  // the -1 has no mark
  EXPECT_EQ(refs[0]->attr("data-value"), "120");
  // A reference of 120 over a bar of 100 is drawn above the bar's top.
  EXPECT_LT(refs[0]->num("y1"), bars[0]->num("y"));
}

TEST(Chart, WritePictureKnowsSvgAndPngAndRefusesOtherNames) {
  test::TempDir dir;
  const std::string svg = line_charts_svg("team", {team_chart()});
  write_picture(svg, dir.file("plot.svg"));
  EXPECT_EQ(test::slurp(dir.file("plot.svg")), svg);
  write_picture(svg, dir.file("plot.png"));
  EXPECT_EQ(test::slurp(dir.file("plot.png")).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_THROW(write_picture(svg, dir.file("plot.jpg")), InputError);
  EXPECT_THROW(check_picture_path("plot.gif"), InputError);
  EXPECT_NO_THROW(check_picture_path("PLOT.PNG"));
}

}  // namespace
}  // namespace termes::render
