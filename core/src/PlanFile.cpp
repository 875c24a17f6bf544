#include "termes/core/PlanFile.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "termes/core/InputError.hpp"
#include "termes/core/JsonCursor.hpp"
#include "termes/core/Limits.hpp"

#include "JsonAppend.hpp"

namespace termes {

using detail::append_cell;
using detail::append_int;

void append_matrix_json(std::string& out, const HeightMap& m) {
  out += '[';
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    if (r) out += ",\n  ";
    out += '[';
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (c) out += ',';
      append_int(out, m(r, c));
    }
    out += ']';
  }
  out += ']';
}

namespace {

// Streams a plan through a bounded buffer, so writing a 13M-action plan
// never holds the whole JSON text in memory.
void emit_plan(const Plan& plan, std::ostream& sink) {
  const Grid& g = plan.workspace;
  detail::ChunkedText chunks(sink);
  std::string& out = chunks.text();
  auto flush_if_full = [&] { chunks.flush_if_full(); };
  out += R"({"format":")";
  out += kPlanFormat;
  out += R"(","tree":")";
  out += plan.tree;  // plain names (parse_plan refuses others), no escaping needed
  out += "\",\n\"input\":{\"rows\":";
  append_int(out, plan.input.rows());
  out += ",\"cols\":";
  append_int(out, plan.input.cols());
  out += ",\"heights\":";
  append_matrix_json(out, plan.input);
  out += "},\n\"workspace\":{\"rows\":";
  append_int(out, g.rows);
  out += ",\"cols\":";
  append_int(out, g.cols);
  out += ",\"row_offset\":";
  append_int(out, plan.row_offset);
  out += ",\"col_offset\":";
  append_int(out, plan.col_offset);
  out += "},\n";
  if (plan.initial) {
    out += "\"initial\":";
    append_matrix_json(out, *plan.initial);
    out += ",\n";
  }
  out += "\"parent\":[";
  for (int32_t i = 0; i < g.cells(); ++i) {
    if (i) out += (i % g.cols == 0) ? ",\n  " : ",";
    append_int(out, plan.parent[static_cast<size_t>(i)]);
    flush_if_full();
  }
  out += "],\n\"actions\":[";
  bool first = true;
  for (const Action& a : plan.actions) {
    out += first ? "\n" : ",\n";
    first = false;
    out += a.op == Op::Add ? "[\"+\"," : "[\"-\",";
    append_int(out, g.row(a.cell));
    out += ',';
    append_int(out, g.col(a.cell));
    if (a.has_route()) {
      out += ",[";
      bool first_step = true;
      for (int32_t cell : plan.route(a)) {
        if (!first_step) out += ',';
        first_step = false;
        append_cell(out, g, cell);
      }
      out += ']';
      if (a.carry) out += ",\"carry\"";
    }
    out += ']';
    flush_if_full();
  }
  out += "],\n\"stats\":{\"adds\":";
  const int64_t adds = plan.adds();
  append_int(out, adds);
  out += ",\"removes\":";
  append_int(out, plan.operations() - adds);
  out += ",\"operations\":";
  append_int(out, plan.operations());
  out += ",\"lower_bound\":";
  append_int(out, plan.lower_bound);
  out += "}}\n";
  chunks.finish();
}

}  // namespace

std::string format_plan(const Plan& plan) {
  std::ostringstream out;
  emit_plan(plan, out);
  return std::move(out).str();
}

void write_plan(const Plan& plan, const std::string& path) {
  detail::write_to_path(path, [&](std::ostream& out) { emit_plan(plan, out); });
}

HeightMap read_matrix_json(JsonCursor& json) {
  std::vector<int32_t> values;
  int64_t rows = 0, cols = -1;
  json.begin_array();
  while (json.next_item()) {
    if (rows >= limits::kMaxInputSide * 4) json.fail("too many rows");
    int64_t count = 0;
    json.begin_array();
    while (json.next_item()) {
      values.push_back(static_cast<int32_t>(json.read_int(0, limits::kMaxHeight)));
      if (static_cast<int64_t>(values.size()) > limits::kMaxWorkspaceCells)
        json.fail("matrix larger than the workspace limit");
      if (++count > limits::kMaxInputSide * 4) json.fail("row too long");
    }
    if (cols < 0) cols = count;
    if (count != cols) json.fail(fmt::format("row has {} values, expected {}", count, cols));
    ++rows;
  }
  if (rows == 0 || cols <= 0) json.fail("empty matrix");
  if (rows * cols > limits::kMaxWorkspaceCells) json.fail("matrix larger than the workspace limit");
  HeightMap m(rows, cols);
  std::copy(values.begin(), values.end(), m.data());
  return m;
}

Plan parse_plan(std::string_view text, const std::string& source) {
  JsonCursor json(text, source);
  Plan plan;
  std::optional<std::string> format;
  std::optional<int64_t> in_rows, in_cols, ws_rows, ws_cols, row_off, col_off;
  std::optional<int64_t> s_adds, s_removes, s_ops;
  bool have_input = false, have_parent = false, have_actions = false;
  std::vector<std::pair<int32_t, int32_t>> coords;  // validated once the workspace is known
  std::vector<std::pair<int32_t, int32_t>> route_coords;
  std::string key, sub;
  json.begin_object();
  while (json.next_key(key)) {
    if (key == "format") {
      format = json.read_string();
      if (*format != kPlanFormat)
        json.fail(fmt::format("unsupported format \"{}\", expected \"{}\"", *format, kPlanFormat));
    } else if (key == "tree") {
      plan.tree = json.read_string();
      const bool plain = std::all_of(plan.tree.begin(), plan.tree.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' ||
               ch == '+' || ch == '-';
      });
      if (static_cast<int64_t>(plan.tree.size()) > limits::kMaxTreeName || !plain)
        json.fail(
            fmt::format("a name of at most {} letters, digits and . _ + -", limits::kMaxTreeName));
    } else if (key == "input") {
      have_input = true;
      json.begin_object();
      while (json.next_key(sub)) {
        if (sub == "rows")
          in_rows = json.read_int(1, limits::kMaxInputSide);
        else if (sub == "cols")
          in_cols = json.read_int(1, limits::kMaxInputSide);
        else if (sub == "heights")
          plan.input = read_matrix_json(json);
        else
          json.skip_value();
      }
    } else if (key == "workspace") {
      json.begin_object();
      while (json.next_key(sub)) {
        if (sub == "rows")
          ws_rows = json.read_int(1, limits::kMaxInputSide * 4);
        else if (sub == "cols")
          ws_cols = json.read_int(1, limits::kMaxInputSide * 4);
        else if (sub == "row_offset")
          row_off = json.read_int(0, limits::kMaxInputSide * 4);
        else if (sub == "col_offset")
          col_off = json.read_int(0, limits::kMaxInputSide * 4);
        else
          json.skip_value();
      }
    } else if (key == "initial") {
      plan.initial = read_matrix_json(json);
    } else if (key == "parent") {
      have_parent = true;
      json.begin_array();
      while (json.next_item()) {
        if (static_cast<int64_t>(plan.parent.size()) >= limits::kMaxWorkspaceCells)
          json.fail("too many entries");
        plan.parent.push_back(
            static_cast<int32_t>(json.read_int(-1, limits::kMaxWorkspaceCells - 1)));
      }
    } else if (key == "actions") {
      have_actions = true;
      json.begin_array();
      while (json.next_item()) {
        if (static_cast<int64_t>(plan.actions.size()) >= limits::kMaxPlanActions)
          json.fail(fmt::format("more than {} actions", limits::kMaxPlanActions));
        Action a;
        json.begin_array();
        if (!json.next_item()) json.fail("expected [op, row, col]");
        const std::string op = json.read_string();
        if (op == "+")
          a.op = Op::Add;
        else if (op == "-")
          a.op = Op::Remove;
        else
          json.fail(fmt::format("unknown op \"{}\", expected \"+\" or \"-\"", op));
        if (!json.next_item()) json.fail("missing row");
        const auto r = static_cast<int32_t>(json.read_int(0, limits::kMaxInputSide * 4));
        if (!json.next_item()) json.fail("missing column");
        const auto c = static_cast<int32_t>(json.read_int(0, limits::kMaxInputSide * 4));
        coords.emplace_back(r, c);
        if (json.next_item()) {
          a.route_offset = static_cast<int32_t>(route_coords.size());
          json.begin_array();
          while (json.next_item()) {
            if (route_coords.size() - static_cast<size_t>(a.route_offset) >=
                limits::kMaxRouteLength)
              json.fail("route too long");
            json.begin_array();
            if (!json.next_item()) json.fail("expected [row, col]");
            const auto rr = static_cast<int32_t>(json.read_int(0, limits::kMaxInputSide * 4));
            if (!json.next_item()) json.fail("expected [row, col]");
            const auto rc = static_cast<int32_t>(json.read_int(0, limits::kMaxInputSide * 4));
            if (json.next_item()) json.fail("expected [row, col]");
            route_coords.emplace_back(rr, rc);
          }
          a.route_length = static_cast<int32_t>(route_coords.size()) - a.route_offset;
          if (json.next_item()) {
            if (json.read_string() != "carry") json.fail("expected \"carry\"");
            a.carry = true;
            if (json.next_item())
              json.fail("too many elements; expected [op, row, col, route?, \"carry\"?]");
          }
        }
        plan.actions.push_back(a);
      }
    } else if (key == "stats") {
      json.begin_object();
      while (json.next_key(sub)) {
        if (sub == "adds")
          s_adds = json.read_int(0, INT64_MAX);
        else if (sub == "removes")
          s_removes = json.read_int(0, INT64_MAX);
        else if (sub == "operations")
          s_ops = json.read_int(0, INT64_MAX);
        else if (sub == "lower_bound")
          plan.lower_bound = json.read_int(0, INT64_MAX);
        else
          json.skip_value();
      }
    } else {
      json.skip_value();  // unknown keys are allowed, for forward compatibility
    }
  }
  json.expect_end();

  auto missing = [&](std::string_view field) {
    throw InputError(source, fmt::format("missing required field \"{}\"", field));
  };
  if (!format) missing("format");
  if (!have_input || plan.input.size() == 0) missing("input.heights");
  if (!ws_rows) missing("workspace.rows");
  if (!ws_cols) missing("workspace.cols");
  if (!row_off) missing("workspace.row_offset");
  if (!col_off) missing("workspace.col_offset");
  if (!have_parent) missing("parent");
  if (!have_actions) missing("actions");
  auto bad = [&](std::string_view field, const std::string& msg) {
    throw InputError(source, fmt::format("{}: {}", field, msg));
  };
  if (in_rows && *in_rows != plan.input.rows())
    bad("input.rows", fmt::format("{} but heights has {} rows", *in_rows, plan.input.rows()));
  if (in_cols && *in_cols != plan.input.cols())
    bad("input.cols", fmt::format("{} but heights has {} columns", *in_cols, plan.input.cols()));
  if (*ws_rows * *ws_cols > limits::kMaxWorkspaceCells)
    bad("workspace", fmt::format("{}x{} is larger than the limit of {} cells", *ws_rows, *ws_cols,
                                 limits::kMaxWorkspaceCells));
  plan.workspace = Grid{static_cast<int32_t>(*ws_rows), static_cast<int32_t>(*ws_cols)};
  plan.row_offset = static_cast<int32_t>(*row_off);
  plan.col_offset = static_cast<int32_t>(*col_off);
  const Grid& g = plan.workspace;
  if (plan.row_offset + plan.input.rows() > g.rows || plan.col_offset + plan.input.cols() > g.cols)
    bad("workspace", "the input does not fit inside the workspace at the given offsets");
  if (static_cast<int64_t>(plan.parent.size()) != g.cells())
    bad("parent",
        fmt::format("{} entries, expected rows*cols = {}", plan.parent.size(), g.cells()));
  for (size_t i = 0; i < plan.parent.size(); ++i)
    if (plan.parent[i] >= g.cells()) bad(fmt::format("parent[{}]", i), "outside the workspace");
  if (plan.initial && (plan.initial->rows() != g.rows || plan.initial->cols() != g.cols))
    bad("initial", fmt::format("{}x{}, expected the {}x{} workspace", plan.initial->rows(),
                               plan.initial->cols(), g.rows, g.cols));
  for (size_t i = 0; i < coords.size(); ++i) {
    const auto [r, c] = coords[i];
    if (!g.contains(r, c))
      bad(fmt::format("actions[{}]", i),
          fmt::format("cell ({}, {}) is outside the {}x{} workspace", r, c, g.rows, g.cols));
    plan.actions[i].cell = g.index(r, c);
  }
  plan.route_cells.reserve(route_coords.size());
  for (size_t i = 0; i < route_coords.size(); ++i) {
    const auto [r, c] = route_coords[i];
    if (!g.contains(r, c))
      bad("actions",
          fmt::format("route cell ({}, {}) is outside the {}x{} workspace", r, c, g.rows, g.cols));
    plan.route_cells.push_back(g.index(r, c));
  }
  const int64_t adds = plan.adds();
  if (s_adds && *s_adds != adds)
    bad("stats.adds", fmt::format("{} but the plan has {} adds", *s_adds, adds));
  if (s_removes && *s_removes != plan.operations() - adds)
    bad("stats.removes",
        fmt::format("{} but the plan has {} removes", *s_removes, plan.operations() - adds));
  if (s_ops && *s_ops != plan.operations())
    bad("stats.operations",
        fmt::format("{} but the plan has {} actions", *s_ops, plan.operations()));
  return plan;
}

Plan read_plan(const std::string& path) {
  const std::string text = read_file_limited(path, limits::kMaxPlanBytes);
  return parse_plan(text, path == "-" ? "<stdin>" : path);
}

bool is_plan_file(const std::string& path) {
  if (path == "-") return false;
  const std::string text = read_file_limited(path, limits::kMaxPlanBytes);
  const auto first = text.find_first_not_of(" \t\r\n");
  return first != std::string::npos && text[first] == '{';
}

}  // namespace termes
