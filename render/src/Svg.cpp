#include "termes/render/Svg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "termes/core/InputError.hpp"
#include "termes/render/Markup.hpp"

namespace termes::render {

namespace {

constexpr double kCos30 = 0.86602540378443865;
constexpr double kMargin = 16;
constexpr double kGap = 40;
constexpr double kTitleBand = 36;
constexpr double kMaxCell = 40;
constexpr double kMinCell = 0.5;
constexpr int kMaxReservoirDrawn = 64;

struct Shades {
  const char* top;
  const char* left;
  const char* right;
};
constexpr Shades kGoal{"#ecc872", "#d3a443", "#a97c2c"};
constexpr Shades kRamp{"#9fd3ef", "#5ea6d3", "#3a78a3"};
constexpr const char* kTreeColour = "#c0392b";
constexpr const char* kStubColour = "#7d3c98";
constexpr const char* kGround = "#eeeeea";

// Coordinates with at most two decimals and no "-0".
std::string num(double v) {
  double r = std::round(v * 100) / 100;
  if (r == 0) r = 0;
  return fmt::format("{}", r);
}

struct Rgb {
  double r, g, b;
};
Rgb mix(Rgb a, Rgb b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}
std::string hex(Rgb c) {
  auto byte = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 255.0))); };
  return fmt::format("#{:02x}{:02x}{:02x}", byte(c.r), byte(c.g), byte(c.b));
}

// Top-down fill of a cell of height h (of at most max_h), by kind of block.
std::string cell_fill(int32_t h, int32_t max_h, bool ramp) {
  if (h <= 0) return "#f7f5f0";
  const double t = max_h > 1 ? static_cast<double>(h - 1) / (max_h - 1) : 0.0;
  return ramp ? hex(mix({207, 232, 245}, {31, 95, 139}, t))
              : hex(mix({243, 223, 162}, {138, 90, 25}, t));
}

class SvgWriter {
 public:
  explicit SvgWriter(const Scene& scene, const RenderOptions& options)
      : s_(scene), o_(options), rows_(scene.rows()), cols_(scene.cols()) {}

  std::string run() {
    check_size();
    layout();
    out_.reserve(static_cast<size_t>(blocks_) * 330 + static_cast<size_t>(rows_ * cols_) * 120 +
                 4096);
    header();
    iso_view();
    top_view();
    legend();
    out_ += "</svg>\n";
    return std::move(out_);
  }

 private:
  int32_t h(int32_t r, int32_t c) const {
    return (r < 0 || c < 0 || r >= rows_ || c >= cols_) ? 0 : s_.heights(r, c);
  }
  int32_t goal(int32_t r, int32_t c) const { return s_.target(r, c); }

  // A cube is hidden when the cubes on its top, its +r side and its +c side
  // all stand: those cover its three visible faces exactly.
  bool hidden(int32_t r, int32_t c, int32_t z) const {
    return o_.cull_hidden && z + 1 < h(r, c) && h(r + 1, c) > z && h(r, c + 1) > z;
  }

  void check_size() {
    const int64_t cells = int64_t{rows_} * cols_;
    if (cells > kMaxRenderCells)
      throw InputError(s_.name, fmt::format("{}x{} cells is too large to draw (limit {} cells)",
                                            rows_, cols_, kMaxRenderCells));
    for (int32_t r = 0; r < rows_; ++r)
      for (int32_t c = 0; c < cols_; ++c) {
        max_h_ = std::max(max_h_, h(r, c));
        for (int32_t z = 0; z < h(r, c); ++z)
          if (!hidden(r, c, z)) ++blocks_;
      }
    if (blocks_ > kMaxRenderBlocks)
      throw InputError(s_.name, fmt::format("{} visible blocks is too many to draw (limit {})",
                                            blocks_, kMaxRenderBlocks));
  }

  // Isometric projection of grid point (r, c) at height z, in units of u_.
  struct Pt {
    double x, y;
  };
  Pt iso(double r, double c, double z) const {
    return {ox_ + (c - r) * kCos30 * u_, oy_ + (c + r) * 0.5 * u_ - z * u_};
  }

  void layout() {
    // Iso extents in units: the ground one cell beyond the grid all round
    // (robots standing outside), and every column's top with room for a
    // robot on it.
    // Grid point (r, c, z) lies (c - r) cos 30 across and (r + c) / 2 - z
    // down; the outside squares span r, c in [-1, rows + 1] x [-1, cols + 1].
    double top_u = 1;  // ground corner (-1, -1) lies one unit up
    for (int32_t r = 0; r < rows_; ++r)
      for (int32_t c = 0; c < cols_; ++c)
        if (h(r, c) > 0) top_u = std::max(top_u, h(r, c) + 0.9 - 0.5 * (r + c));
    const double width_u = (rows_ + cols_ + 4) * kCos30;
    const double height_u = 0.5 * (rows_ + cols_ + 2) + top_u;
    if (o_.cell > 0) {
      u_ = s_cell_ = o_.cell;
    } else {
      u_ = std::clamp(std::min(o_.view_width / width_u, o_.view_height / height_u), kMinCell,
                      kMaxCell);
      s_cell_ = std::clamp(std::min(o_.view_width / (cols_ + 2), o_.view_height / (rows_ + 2)),
                           kMinCell, kMaxCell);
    }
    const double x0 = kMargin, y0 = kMargin + kTitleBand;
    iso_w_ = width_u * u_;
    iso_h_ = height_u * u_;
    ox_ = x0 + (rows_ + 2) * kCos30 * u_;
    oy_ = y0 + top_u * u_;
    tx_ = x0 + iso_w_ + kGap;
    ty_ = y0;
    for (const RobotMark& m : s_.robots)
      if (m.place == RobotPlace::Reservoir) ++reservoir_;
    const double top_w = (cols_ + 2) * s_cell_;
    strip_h_ = reservoir_ > 0 ? 30 : 0;
    const double top_h = (rows_ + 2) * s_cell_ + strip_h_;
    title_ = o_.title.empty() ? default_title() : o_.title;
    legend_y_ = y0 + std::max(iso_h_, top_h) + 12;
    width_ = std::ceil(
        std::max({tx_ + std::max(top_w, reservoir_ ? 220.0 : 0.0) + kMargin,
                  2 * kMargin + 7.6 * static_cast<double>(title_.size()), 2 * kMargin + 720}));
    if (o_.legend) {
      legend_ = legend_items();
      // Lay the items out in rows that fit the picture's width.
      double x = kMargin;
      int rows = 1;
      for (LegendItem& item : legend_) {
        const double w = 20 + 7.2 * static_cast<double>(item.label.size()) + 18;
        if (x > kMargin && x + w > width_ - kMargin) {
          x = kMargin;
          ++rows;
        }
        item.x = x;
        item.y = legend_y_ + (rows - 1) * 22.0;
        x += w;
      }
      legend_h_ = rows * 22.0 + 8;
    }
    height_ = std::ceil(legend_y_ + legend_h_ + kMargin);
  }

  std::string default_title() const {
    const int64_t ops = s_.adds + s_.removes;
    switch (s_.kind) {
      case SceneKind::Structure:
        return fmt::format("{}: structure {}x{}, {} blocks, tallest {}", s_.name, rows_, cols_,
                           sum_of_heights(s_.heights), max_h_);
      case SceneKind::Plan:
        return fmt::format(
            "{}: plan ({}), {}x{} workspace, step {} of {}: operations so far {} ({} adds, {} "
            "removes), {} temporary blocks",
            s_.name, s_.tree, rows_, cols_, s_.step, s_.steps, ops, s_.adds, s_.removes,
            s_.temporary_blocks());
      case SceneKind::Schedule: {
        const auto on = std::count_if(s_.robots.begin(), s_.robots.end(), [](const RobotMark& m) {
          return m.place != RobotPlace::Reservoir;
        });
        return fmt::format(
            "{}: schedule, {} robots, tick {} of {}: operations so far {} of {} ({} places, {} "
            "removes), {} robots on the grid",
            s_.name, s_.robots.size(), s_.step, s_.steps, ops, s_.operations_total, s_.adds,
            s_.removes, on);
      }
    }
    return s_.name;
  }

  template <typename... Args>
  void put(fmt::format_string<Args...> f, Args&&... args) {
    fmt::format_to(std::back_inserter(out_), f, std::forward<Args>(args)...);
  }

  void header() {
    put("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
        "viewBox=\"0 0 {0} {1}\" font-family=\"DejaVu Sans, Verdana, sans-serif\" "
        "data-kind=\"{2}\" data-rows=\"{3}\" data-cols=\"{4}\" data-step=\"{5}\" "
        "data-steps=\"{6}\">\n",
        width_, height_,
        s_.kind == SceneKind::Structure ? "structure"
        : s_.kind == SceneKind::Plan    ? "plan"
                                        : "schedule",
        rows_, cols_, s_.step, s_.steps);
    put("<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n");
    put("<text class=\"title\" x=\"{}\" y=\"{}\" font-size=\"15\" fill=\"#222\">{}</text>\n",
        num(kMargin), num(kMargin + 16), markup_escape(title_));
  }

  void polygon(const char* cls, const char* fill, std::initializer_list<Pt> pts) {
    put("<polygon class=\"{}\" fill=\"{}\" points=\"", cls, fill);
    bool first = true;
    for (const Pt& p : pts) {
      if (!first) out_ += ' ';
      first = false;
      put("{},{}", num(p.x), num(p.y));
    }
    out_ += "\"/>";
  }

  void cube(int32_t r, int32_t c, int32_t z) {
    const bool ramp = z >= goal(r, c);
    const Shades& sh = ramp ? kRamp : kGoal;
    put("<g class=\"block {}\" data-r=\"{}\" data-c=\"{}\" data-z=\"{}\">", ramp ? "ramp" : "goal",
        r, c, z);
    const double z1 = z + 1;
    polygon("top", sh.top,
            {iso(r, c, z1), iso(r, c + 1, z1), iso(r + 1, c + 1, z1), iso(r + 1, c, z1)});
    polygon("left", sh.left,
            {iso(r + 1, c, z1), iso(r + 1, c + 1, z1), iso(r + 1, c + 1, z), iso(r + 1, c, z)});
    polygon("right", sh.right,
            {iso(r, c + 1, z1), iso(r + 1, c + 1, z1), iso(r + 1, c + 1, z), iso(r, c + 1, z)});
    out_ += "</g>\n";
  }

  void iso_robot(const RobotMark& m) {
    const int32_t base = m.place == RobotPlace::Cell ? h(m.row, m.col) : 0;
    const double rad = 0.3 * u_;
    Pt p = iso(m.row + 0.5, m.col + 0.5, base);
    p.y -= rad;
    put("<g class=\"robot-iso\" data-robot=\"{}\" data-r=\"{}\" data-c=\"{}\">"
        "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\" stroke=\"#222\" stroke-width=\"{}\"/>",
        m.id, m.row, m.col, num(p.x), num(p.y), num(rad), robot_colour(m.id),
        num(std::max(0.5, 0.04 * u_)));
    if (m.carrying)
      put("<rect class=\"carried\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" "
          "stroke=\"#222\" stroke-width=\"{}\"/>",
          num(p.x - 0.15 * u_), num(p.y - rad - 0.32 * u_), num(0.3 * u_), num(0.3 * u_), kGoal.top,
          num(std::max(0.5, 0.03 * u_)));
    out_ += "</g>\n";
  }

  void iso_view() {
    put("<g id=\"iso\">\n");
    // The ground, with the grid on it when the cells are big enough.
    put("<polygon class=\"ground\" fill=\"{}\" stroke=\"#c8c8c0\" points=\"{},{} {},{} {},{} "
        "{},{}\"/>\n",
        kGround, num(iso(0, 0, 0).x), num(iso(0, 0, 0).y), num(iso(0, cols_, 0).x),
        num(iso(0, cols_, 0).y), num(iso(rows_, cols_, 0).x), num(iso(rows_, cols_, 0).y),
        num(iso(rows_, 0, 0).x), num(iso(rows_, 0, 0).y));
    if (u_ >= 6) {
      put("<g class=\"ground-grid\" stroke=\"#dcdcd4\" stroke-width=\"0.5\">");
      for (int32_t r = 1; r < rows_; ++r)
        put("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>", num(iso(r, 0, 0).x),
            num(iso(r, 0, 0).y), num(iso(r, cols_, 0).x), num(iso(r, cols_, 0).y));
      for (int32_t c = 1; c < cols_; ++c)
        put("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>", num(iso(0, c, 0).x),
            num(iso(0, c, 0).y), num(iso(rows_, c, 0).x), num(iso(rows_, c, 0).y));
      out_ += "</g>\n";
    }
    // Robots by diagonal r + c (outside squares reach -1 .. rows + cols - 1).
    const int32_t diagonals = rows_ + cols_ + 1;
    std::vector<std::vector<const RobotMark*>> robots_on(static_cast<size_t>(diagonals));
    for (const RobotMark& m : s_.robots)
      if (m.place != RobotPlace::Reservoir)
        robots_on[static_cast<size_t>(m.row + m.col + 1)].push_back(&m);
    // Back to front: by diagonal, and within a column from the ground up;
    // columns on one diagonal never overlap.
    put("<g class=\"blocks\" stroke=\"#2b2b2b\" stroke-opacity=\"0.35\" stroke-width=\"{}\" "
        "stroke-linejoin=\"round\">\n",
        num(std::clamp(0.03 * u_, 0.2, 1.0)));
    for (int32_t d = -1; d < rows_ + cols_; ++d) {
      for (int32_t r = std::max(0, d - cols_ + 1); r <= std::min(d, rows_ - 1); ++r) {
        const int32_t c = d - r;
        for (int32_t z = 0; z < h(r, c); ++z)
          if (!hidden(r, c, z)) cube(r, c, z);
      }
      for (const RobotMark* m : robots_on[static_cast<size_t>(d + 1)]) iso_robot(*m);
    }
    out_ += "</g>\n</g>\n";
  }

  Pt centre(int32_t r, int32_t c) const {
    return {tx_ + (c + 1.5) * s_cell_, ty_ + (r + 1.5) * s_cell_};
  }

  void top_view() {
    const double s = s_cell_;
    put("<g id=\"top\">\n");
    const bool labels = s >= 14;
    put("<g class=\"cells\" stroke=\"#ffffff\" stroke-width=\"{}\">\n", num(std::min(1.0, s / 16)));
    for (int32_t r = 0; r < rows_; ++r)
      for (int32_t c = 0; c < cols_; ++c) {
        const int32_t hv = h(r, c), gv = goal(r, c);
        put("<rect class=\"cell{}\" data-r=\"{}\" data-c=\"{}\" data-h=\"{}\" data-target=\"{}\" "
            "x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"/>\n",
            hv < gv ? " unfinished" : "", r, c, hv, gv, num(tx_ + (c + 1) * s),
            num(ty_ + (r + 1) * s), num(s), num(s), cell_fill(hv, max_h_, hv > gv));
      }
    out_ += "</g>\n";
    // Cells still below their goal: a dashed frame inside the cell.
    put("<g class=\"unfinished-marks\" fill=\"none\" stroke=\"#9a9a9a\" stroke-width=\"{}\" "
        "stroke-dasharray=\"{} {}\">",
        num(std::max(0.4, s / 20)), num(std::max(1.0, s / 8)), num(std::max(1.0, s / 8)));
    for (int32_t r = 0; r < rows_; ++r)
      for (int32_t c = 0; c < cols_; ++c)
        if (h(r, c) < goal(r, c))
          put("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/>", num(tx_ + (c + 1.15) * s),
              num(ty_ + (r + 1.15) * s), num(0.7 * s), num(0.7 * s));
    out_ += "</g>\n";
    put("<rect class=\"workspace-outline\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" "
        "fill=\"none\" stroke=\"#c8c8c0\" stroke-width=\"1\"/>\n",
        num(tx_ + s), num(ty_ + s), num(cols_ * s), num(rows_ * s));
    if (s_.kind == SceneKind::Plan && s_.input_rows > 0)
      put("<rect class=\"input-outline\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" "
          "fill=\"none\" "
          "stroke=\"#555\" stroke-width=\"1\" stroke-dasharray=\"4 3\"/>\n",
          num(tx_ + (s_.input_col + 1) * s), num(ty_ + (s_.input_row + 1) * s),
          num(s_.input_cols * s), num(s_.input_rows * s));
    if (s_.last_cell >= 0) {
      const int32_t r = s_.last_cell / cols_, c = s_.last_cell % cols_;
      put("<rect class=\"last-action\" data-r=\"{}\" data-c=\"{}\" x=\"{}\" y=\"{}\" width=\"{}\" "
          "height=\"{}\" fill=\"none\" stroke=\"#111\" stroke-width=\"{}\"/>\n",
          r, c, num(tx_ + (c + 1) * s), num(ty_ + (r + 1) * s), num(s), num(s),
          num(std::max(1.0, s / 10)));
    }
    if (o_.tree && !s_.parent.empty()) tree();
    if (labels) {
      put("<g class=\"height-labels\" font-size=\"{}\" text-anchor=\"middle\" fill=\"#222\" "
          "stroke=\"#ffffff\" stroke-width=\"{}\" "
          "stroke-opacity=\"0.75\" paint-order=\"stroke\">\n",
          num(0.42 * s), num(0.12 * s));
      for (int32_t r = 0; r < rows_; ++r)
        for (int32_t c = 0; c < cols_; ++c)
          if (h(r, c) > 0) {
            const Pt p = centre(r, c);
            put("<text class=\"height-label\" x=\"{}\" y=\"{}\">{}</text>\n", num(p.x),
                num(p.y + 0.15 * s), h(r, c));
          }
      out_ += "</g>\n";
    }
    top_robots();
    out_ += "</g>\n";
  }

  void tree() {
    const double s = s_cell_;
    put("<g class=\"tree\" stroke-linecap=\"round\" stroke-opacity=\"0.85\" stroke-width=\"{}\">\n",
        num(std::max(0.6, s / 12)));
    for (int32_t cell = 0; cell < rows_ * cols_; ++cell) {
      const int32_t p = s_.parent[static_cast<size_t>(cell)];
      const int32_t r = cell / cols_, c = cell % cols_;
      const Pt a = centre(r, c);
      if (p != kReservoir) {
        const Pt b = centre(p / cols_, p % cols_);
        put("<line class=\"tree-edge\" data-from=\"{}\" data-to=\"{}\" x1=\"{}\" y1=\"{}\" "
            "x2=\"{}\" y2=\"{}\" stroke=\"{}\"/>\n",
            cell, p, num(a.x), num(a.y), num(b.x), num(b.y), kTreeColour);
        continue;
      }
      // An edge to S: a stub from the cell out across the nearest boundary.
      Pt b = a;
      if (r == 0)
        b.y -= s;
      else if (c == 0)
        b.x -= s;
      else if (r == rows_ - 1)
        b.y += s;
      else if (c == cols_ - 1)
        b.x += s;
      else
        b.y -= 0.4 * s;  // not on the boundary: S cannot be its parent; mark it anyway
      put("<line class=\"tree-stub\" data-cell=\"{}\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" "
          "stroke=\"{}\"/>\n",
          cell, num(a.x), num(a.y), num(b.x), num(b.y), kStubColour);
    }
    out_ += "</g>\n";
  }

  void robot_glyph(const RobotMark& m, Pt p, double rad, const char* place) {
    put("<g class=\"robot\" data-robot=\"{}\" data-place=\"{}\" data-r=\"{}\" data-c=\"{}\" "
        "data-carrying=\"{}\"><circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\" stroke=\"#222\" "
        "stroke-width=\"{}\"/>",
        m.id, place, m.row, m.col, m.carrying ? 1 : 0, num(p.x), num(p.y), num(rad),
        robot_colour(m.id), num(std::max(0.5, rad / 8)));
    if (rad >= 6)
      put("<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"middle\" fill=\"#fff\">{}</text>",
          num(p.x), num(p.y + 0.35 * rad), num(0.9 * rad), m.id);
    if (m.carrying)
      put("<rect class=\"carried\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" "
          "stroke=\"#222\" stroke-width=\"{}\"/>",
          num(p.x + 0.45 * rad), num(p.y - 1.15 * rad), num(0.7 * rad), num(0.7 * rad), kGoal.left,
          num(std::max(0.4, rad / 10)));
    out_ += "</g>\n";
  }

  void top_robots() {
    const double rad = 0.34 * s_cell_;
    for (const RobotMark& m : s_.robots)
      if (m.place != RobotPlace::Reservoir)
        robot_glyph(m, centre(m.row, m.col), rad, m.place == RobotPlace::Cell ? "cell" : "outside");
    if (reservoir_ == 0) return;
    const double y = ty_ + (rows_ + 2) * s_cell_ + 18;
    put("<g class=\"reservoir\"><text x=\"{}\" y=\"{}\" font-size=\"12\" fill=\"#444\">in the "
        "reservoir:</text>\n",
        num(tx_), num(y + 4));
    int drawn = 0;
    double x = tx_ + 92;
    for (const RobotMark& m : s_.robots) {
      if (m.place != RobotPlace::Reservoir) continue;
      if (drawn == kMaxReservoirDrawn) {
        put("<text x=\"{}\" y=\"{}\" font-size=\"12\" fill=\"#444\">+{} more</text>\n", num(x),
            num(y + 4), reservoir_ - drawn);
        break;
      }
      robot_glyph(m, {x, y}, 7, "reservoir");
      x += 20;
      ++drawn;
    }
    out_ += "</g>\n";
  }

  struct LegendItem {
    const char* item;
    std::string swatch;  ///< a format taking {0} x, {1} y, {2} x+7, {3} y+7, {4} x+14, {5} y+14
    std::string label;
    double x = 0, y = 0;
  };

  std::vector<LegendItem> legend_items() const {
    std::vector<LegendItem> items;
    const std::string square = "<rect x=\"{0}\" y=\"{1}\" width=\"14\" height=\"14\" fill=\"";
    items.push_back(
        {"goal", square + kGoal.top + "\" stroke=\"" + kGoal.right + "\"/>", "goal block"});
    items.push_back({"ramp", square + kRamp.top + "\" stroke=\"" + kRamp.right + "\"/>",
                     "temporary (ramp) block"});
    if (s_.kind != SceneKind::Structure)
      items.push_back({"unfinished",
                       square + "#f7f5f0\" stroke=\"#9a9a9a\" stroke-dasharray=\"2 2\"/>",
                       "below its goal height"});
    if (o_.tree && !s_.parent.empty()) {
      items.push_back({"tree-edge",
                       std::string("<line x1=\"{0}\" y1=\"{3}\" x2=\"{4}\" y2=\"{3}\" stroke=\"") +
                           kTreeColour + "\" stroke-width=\"2\"/>",
                       "tree edge"});
      items.push_back({"tree-stub",
                       std::string("<line x1=\"{2}\" y1=\"{1}\" x2=\"{2}\" y2=\"{5}\" stroke=\"") +
                           kStubColour + "\" stroke-width=\"2\"/>",
                       "edge to the reservoir S"});
    }
    if (!s_.robots.empty())
      items.push_back({"robot",
                       std::string("<circle cx=\"{2}\" cy=\"{3}\" r=\"6\" fill=\"") +
                           robot_colour(0) +
                           "\" stroke=\"#222\"/><rect x=\"{4}\" y=\"{1}\" width=\"5\" "
                           "height=\"5\" fill=\"" +
                           kGoal.left + "\" stroke=\"#222\" stroke-width=\"0.5\"/>",
                       "robot, by id (square: carrying a block)"});
    if (s_.last_cell >= 0)
      items.push_back({"last-action", square + "none\" stroke=\"#111\" stroke-width=\"2\"/>",
                       "last operation"});
    return items;
  }

  void legend() {
    if (!o_.legend) return;
    put("<g class=\"legend\">\n");
    for (const LegendItem& item : legend_) {
      const double x = item.x, y = item.y;
      put("<g class=\"legend-item\" data-item=\"{}\">", item.item);
      fmt::format_to(std::back_inserter(out_), fmt::runtime(item.swatch), num(x), num(y),
                     num(x + 7), num(y + 7), num(x + 14), num(y + 14));
      put("<text x=\"{}\" y=\"{}\" font-size=\"12\" fill=\"#333\">{}</text></g>\n", num(x + 20),
          num(y + 11.5), markup_escape(item.label));
    }
    out_ += "</g>\n";
  }

  const Scene& s_;
  const RenderOptions& o_;
  int32_t rows_, cols_;
  int32_t max_h_ = 0;
  int64_t blocks_ = 0;
  int64_t reservoir_ = 0;
  double u_ = 1, s_cell_ = 1;
  double ox_ = 0, oy_ = 0, tx_ = 0, ty_ = 0;
  double iso_w_ = 0, iso_h_ = 0, strip_h_ = 0, legend_y_ = 0, legend_h_ = 0;
  std::vector<LegendItem> legend_;
  double width_ = 0, height_ = 0;
  std::string title_;
  std::string out_;
};

}  // namespace

std::string render_svg(const Scene& scene, const RenderOptions& options) {
  return SvgWriter(scene, options).run();
}

}  // namespace termes::render
