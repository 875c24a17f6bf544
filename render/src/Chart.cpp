#include "termes/render/Chart.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "termes/render/Markup.hpp"

namespace termes::render {

namespace {

// Tableau's ten colours: distinct, and readable on white.
constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
constexpr int kPaletteSize = 10;

const char* colour(int index) {
  return kPalette[((index % kPaletteSize) + kPaletteSize) % kPaletteSize];
}

constexpr double kPanelW = 440, kPanelH = 320;
constexpr double kLeft = 64, kRight = 16, kTop = 34, kBottom = 48;

/// Round tick values covering [0, hi]: steps of 1, 2 or 5 times a power of
/// ten, about five of them.
std::vector<double> ticks_to(double hi) {
  if (!(hi > 0)) hi = 1;
  const double raw = hi / 5;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * power;
    if (step >= raw) break;
  }
  std::vector<double> t;
  for (int i = 0; i * step <= hi * (1 + 1e-9) || t.size() < 2; ++i) t.push_back(i * step);
  if (t.back() < hi) t.push_back(t.back() + step);
  return t;
}

std::string number(double v) {
  if (std::abs(v - std::round(v)) < 1e-9)
    return fmt::format("{}", static_cast<long long>(std::llround(v)));
  return fmt::format("{:g}", v);
}

struct Frame {
  double x0, y0, w, h;  // plot area, y0 = top
};

/// Axes with horizontal grid lines at the y ticks; returns the y scale top.
double draw_y_axis(std::string& out, const Frame& f, double hi, const std::string& label) {
  const std::vector<double> ticks = ticks_to(hi);
  const double top = ticks.back();
  for (double t : ticks) {
    const double y = f.y0 + f.h - f.h * t / top;
    out += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#e0e0e0\"/>"
        "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\" font-size=\"11\">{}</text>\n",
        f.x0, y, f.x0 + f.w, y, f.x0 - 6, y + 4, number(t));
  }
  out += fmt::format(
      "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#333\"/>"
      "<line x1=\"{0:.1f}\" y1=\"{2:.1f}\" x2=\"{3:.1f}\" y2=\"{2:.1f}\" stroke=\"#333\"/>\n",
      f.x0, f.y0, f.y0 + f.h, f.x0 + f.w);
  out += fmt::format(
      "<text transform=\"translate({:.1f},{:.1f}) rotate(-90)\" text-anchor=\"middle\" "
      "font-size=\"12\">{}</text>\n",
      f.x0 - 48, f.y0 + f.h / 2, markup_escape(label));
  return top;
}

std::string svg_open(double w, double h) {
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" "
      "viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"DejaVu Sans, sans-serif\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      w, h);
}

/// A legend in rows under the panels, entries from left to right.
double draw_legend(std::string& out, double y, double width,
                   const std::vector<std::pair<std::string, std::string>>& entries,
                   const std::vector<bool>& dashed) {
  double x = kLeft;
  for (size_t i = 0; i < entries.size(); ++i) {
    const double w = 34 + 7.0 * static_cast<double>(entries[i].first.size());
    if (x + w > width && x > kLeft) {
      x = kLeft;
      y += 18;
    }
    out += fmt::format(
        "<g class=\"legend-entry\"><line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" "
        "stroke=\"{}\" stroke-width=\"3\"{}/><text x=\"{:.1f}\" y=\"{:.1f}\" "
        "font-size=\"11\">{}</text></g>\n",
        x, y - 4, x + 22, y - 4, entries[i].second,
        i < dashed.size() && dashed[i] ? " stroke-dasharray=\"5,3\"" : "", x + 27, y,
        markup_escape(entries[i].first));
    x += w;
  }
  return y + 18;
}

}  // namespace

std::string line_charts_svg(const std::string& title, const std::vector<LineChart>& panels) {
  const double width = std::max<double>(1, static_cast<double>(panels.size())) * kPanelW;
  std::string body;
  // The legend lists each series name once, in first-seen order.
  std::vector<std::pair<std::string, std::string>> legend;
  std::vector<bool> legend_dashed;
  std::map<std::string, size_t> seen;
  for (size_t p = 0; p < panels.size(); ++p) {
    const LineChart& chart = panels[p];
    const Frame f{static_cast<double>(p) * kPanelW + kLeft, kTop + 22, kPanelW - kLeft - kRight,
                  kPanelH - kTop - kBottom};
    body += fmt::format("<g class=\"panel\" data-title=\"{}\">\n", markup_escape(chart.title));
    body += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" font-size=\"13\" "
        "font-weight=\"bold\">{}</text>\n",
        f.x0 + f.w / 2, f.y0 - 10, markup_escape(chart.title));
    double x_lo = INFINITY, x_hi = -INFINITY, y_hi = 0;
    std::vector<double> xs;
    for (const ChartSeries& s : chart.series)
      for (auto [x, y] : s.points) {
        const double gx = chart.log2_x ? std::log2(x) : x;
        x_lo = std::min(x_lo, gx);
        x_hi = std::max(x_hi, gx);
        y_hi = std::max(y_hi, y);
        xs.push_back(x);
      }
    if (!(x_hi > x_lo)) {
      x_lo = std::isfinite(x_lo) ? x_lo - 1 : 0;
      x_hi = x_lo + 2;
    }
    const double y_top = draw_y_axis(body, f, y_hi, chart.y_label);
    auto px = [&](double x) {
      const double gx = chart.log2_x ? std::log2(x) : x;
      return f.x0 + f.w * (gx - x_lo) / (x_hi - x_lo);
    };
    auto py = [&](double y) { return f.y0 + f.h - f.h * y / y_top; };
    // x ticks: the data's own x values on a log2 axis (team sizes), else
    // round values.
    std::vector<double> x_ticks;
    if (chart.log2_x) {
      std::sort(xs.begin(), xs.end());
      xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
      x_ticks = xs;
    } else {
      for (double t : ticks_to(x_hi))
        if (t >= x_lo) x_ticks.push_back(t);
    }
    for (double t : x_ticks)
      body += fmt::format(
          "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" "
          "font-size=\"11\">{}</text>\n",
          px(t), f.y0 + f.h + 16, number(t));
    body += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" font-size=\"12\">{}</text>\n",
        f.x0 + f.w / 2, f.y0 + f.h + 36, markup_escape(chart.x_label));
    for (size_t i = 0; i < chart.series.size(); ++i) {
      const ChartSeries& s = chart.series[i];
      const int c = s.colour >= 0 ? s.colour : static_cast<int>(i);
      if (!seen.count(s.name)) {
        seen[s.name] = legend.size();
        legend.emplace_back(s.name, colour(c));
        legend_dashed.push_back(s.dashed);
      }
      std::vector<std::pair<double, double>> pts = s.points;
      std::sort(pts.begin(), pts.end());
      std::string d, data;
      for (auto [x, y] : pts) {
        d += fmt::format("{}{:.1f},{:.1f}", d.empty() ? "M" : " L", px(x), py(y));
        data += fmt::format("{}{}:{}", data.empty() ? "" : " ", number(x), number(y));
      }
      body += fmt::format(
          "<path class=\"series\" data-name=\"{}\" data-points=\"{}\" d=\"{}\" fill=\"none\" "
          "stroke=\"{}\" stroke-width=\"2\"{}/>\n",
          markup_escape(s.name), data, d, colour(c), s.dashed ? " stroke-dasharray=\"5,3\"" : "");
      if (!s.dashed)
        for (auto [x, y] : pts)
          body += fmt::format(
              "<circle class=\"point\" data-x=\"{}\" data-y=\"{}\" cx=\"{:.1f}\" cy=\"{:.1f}\" "
              "r=\"2.5\" fill=\"{}\"/>\n",
              number(x), number(y), px(x), py(y), colour(c));
    }
    body += "</g>\n";
  }
  std::string legend_svg;
  const double bottom = draw_legend(legend_svg, kPanelH + 28, width, legend, legend_dashed);
  std::string out = svg_open(width, bottom + 4);
  out += fmt::format(
      "<text x=\"{:.1f}\" y=\"22\" text-anchor=\"middle\" font-size=\"15\" "
      "font-weight=\"bold\">{}</text>\n",
      width / 2, markup_escape(title));
  out += body + legend_svg + "</svg>\n";
  return out;
}

std::string bar_chart_svg(const BarChart& chart) {
  const size_t groups = chart.categories.size(), per = std::max<size_t>(1, chart.series.size());
  const double group_w = std::max(40.0, 14.0 * static_cast<double>(per) + 16);
  const double width = kLeft + kRight + group_w * static_cast<double>(std::max<size_t>(1, groups));
  const Frame f{kLeft, kTop + 10, width - kLeft - kRight, kPanelH - kTop - kBottom};
  double hi = 0;
  for (const auto& row : chart.values)
    for (double v : row) hi = std::max(hi, v);
  for (const auto& row : chart.references)
    for (double v : row) hi = std::max(hi, v);
  std::string body;
  const double top = draw_y_axis(body, f, hi, chart.y_label);
  auto py = [&](double y) { return f.y0 + f.h - f.h * y / top; };
  const double bar_w = (group_w - 16) / static_cast<double>(per);
  for (size_t g = 0; g < groups; ++g) {
    const double gx = f.x0 + group_w * static_cast<double>(g) + 8;
    const std::string cat = markup_escape(chart.categories[g]);
    for (size_t s = 0; s < chart.series.size(); ++s) {
      const double v =
          g < chart.values.size() && s < chart.values[g].size() ? chart.values[g][s] : 0;
      const double x = gx + bar_w * static_cast<double>(s);
      body += fmt::format(
          "<rect class=\"bar\" data-category=\"{}\" data-series=\"{}\" data-value=\"{}\" "
          "x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"/>\n",
          cat, markup_escape(chart.series[s]), number(v), x, py(v), bar_w - 1, f.y0 + f.h - py(v),
          colour(static_cast<int>(s)));
      if (g < chart.references.size() && s < chart.references[g].size() &&
          chart.references[g][s] >= 0) {
        const double r = chart.references[g][s];
        body += fmt::format(
            "<line class=\"reference\" data-category=\"{}\" data-series=\"{}\" data-value=\"{}\" "
            "x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"black\" "
            "stroke-width=\"2.5\"/>\n",
            cat, markup_escape(chart.series[s]), number(r), x - 1, py(r), x + bar_w, py(r));
      }
    }
    body += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" font-size=\"11\">{}</text>\n",
        gx + (group_w - 16) / 2, f.y0 + f.h + 16, cat);
  }
  std::vector<std::pair<std::string, std::string>> legend;
  std::vector<bool> dashed;
  for (size_t s = 0; s < chart.series.size(); ++s) {
    legend.emplace_back(chart.series[s], colour(static_cast<int>(s)));
    dashed.push_back(false);
  }
  if (!chart.references.empty()) {
    legend.emplace_back(chart.reference_name, "black");
    dashed.push_back(false);
  }
  std::string legend_svg;
  const double bottom =
      draw_legend(legend_svg, kPanelH + 4, std::max(width, 480.0), legend, dashed);
  std::string out = svg_open(std::max(width, 480.0), bottom + 4);
  out += fmt::format(
      "<text x=\"{:.1f}\" y=\"22\" text-anchor=\"middle\" font-size=\"15\" "
      "font-weight=\"bold\">{}</text>\n",
      std::max(width, 480.0) / 2, markup_escape(chart.title));
  out += body + legend_svg + "</svg>\n";
  return out;
}

}  // namespace termes::render
