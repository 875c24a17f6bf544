#pragma once
// Plots of benchmark results, as SVG: `termes bench robots --plot` and
// `termes bench table1 --plot`.
#include <string>
#include <utility>
#include <vector>

namespace termes::render {

/// One line of a line chart: its points joined in x order.
struct ChartSeries {
  std::string name;
  std::vector<std::pair<double, double>> points;
  bool dashed = false;  ///< a bound or an ideal rather than a measurement
  int colour = -1;      ///< palette index; -1 = the series' position
};

/// One panel of line charts: a title, labelled axes and its series.
struct LineChart {
  std::string title, x_label, y_label;
  bool log2_x = false;  ///< team sizes 1, 2, 4 ... spread evenly
  std::vector<ChartSeries> series;
};

/// Line chart panels side by side under `title`, each with its own axes
/// (ticks at round values, or at the data's x values when log2_x) and a
/// legend below. Elements carry classes for programs that read the picture
/// back: `g.panel[data-title]`, `path.series[data-name][data-points]`,
/// `circle.point[data-x][data-y]`.
std::string line_charts_svg(const std::string& title, const std::vector<LineChart>& panels);

/// Grouped bars: for each category, one bar per series; optional reference
/// values (a published number, say) drawn as a black mark across the bar.
struct BarChart {
  std::string title, y_label;
  std::vector<std::string> series;          ///< legend names, one per bar in a group
  std::vector<std::string> categories;      ///< group labels along x
  std::vector<std::vector<double>> values;  ///< [category][series]
  /// Same shape as values, or empty; a negative entry means no mark.
  std::vector<std::vector<double>> references;
  std::string reference_name;  ///< the legend entry of the marks
};

/// The bar chart as SVG: `rect.bar[data-category][data-series][data-value]`,
/// `line.reference[data-category][data-series][data-value]`.
std::string bar_chart_svg(const BarChart& chart);

}  // namespace termes::render
