#include "termes/core/ScheduleFile.hpp"

#include <algorithm>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "termes/core/InputError.hpp"
#include "termes/core/JsonCursor.hpp"
#include "termes/core/Limits.hpp"
#include "termes/core/PlanFile.hpp"

#include "JsonAppend.hpp"

namespace termes {

using detail::append_int;

namespace {

// Streams a schedule through a bounded buffer, one event per line, so that
// writing millions of events never holds the whole JSON text in memory.
void emit_schedule(const Schedule& s, std::ostream& sink) {
  const Grid& g = s.workspace;
  detail::ChunkedText chunks(sink);
  std::string& out = chunks.text();
  auto flush_if_full = [&] { chunks.flush_if_full(); };
  out += R"({"format":")";
  out += kScheduleFormat;
  out += R"(","workspace":{"rows":)";
  append_int(out, g.rows);
  out += ",\"cols\":";
  append_int(out, g.cols);
  out += "},\n";
  if (s.initial) {
    out += "\"initial\":";
    append_matrix_json(out, *s.initial);
    out += ",\n";
  }
  out += "\"target\":";
  append_matrix_json(out, s.target);
  out += ",\n\"robots\":";
  append_int(out, s.robots);
  out += ",\"makespan\":";
  append_int(out, s.makespan);
  out += ",\n\"events\":[";
  bool first = true;
  for (const ScheduleEvent& e : s.events) {
    out += first ? "\n[" : ",\n[";
    first = false;
    append_int(out, e.tick);
    out += ',';
    append_int(out, e.robot);
    out += ",\"";
    out += action_name(e.action);
    out += '"';
    if (e.action != RobotAction::Exit) {
      out += ',';
      append_int(out, g.row(e.cell));
      out += ',';
      append_int(out, g.col(e.cell));
      if (e.action == RobotAction::Enter) out += e.carry ? ",1" : ",0";
    }
    out += ']';
    flush_if_full();
  }
  out += "]}\n";
  chunks.finish();
}

// The shape of each action's event, for arity errors.
std::string_view event_shape(RobotAction a) {
  switch (a) {
    case RobotAction::Enter: return "[tick, robot, \"enter\", row, col, carry]";
    case RobotAction::Exit: return "[tick, robot, \"exit\"]";
    default: return "[tick, robot, action, row, col]";
  }
}

}  // namespace

std::string format_schedule(const Schedule& schedule) {
  std::ostringstream out;
  emit_schedule(schedule, out);
  return std::move(out).str();
}

void write_schedule(const Schedule& schedule, const std::string& path) {
  detail::write_to_path(path, [&](std::ostream& out) { emit_schedule(schedule, out); });
}

Schedule parse_schedule(std::string_view text, const std::string& source) {
  JsonCursor json(text, source);
  Schedule s;
  std::optional<std::string> format;
  std::optional<int64_t> ws_rows, ws_cols, robots, makespan;
  std::optional<Grid> grid;  // known once the workspace object has been read
  bool have_target = false, have_events = false;
  // Rarely, "events" comes before "workspace" or "robots": cells and robot
  // ids read then are validated at the end, without a line and column.
  struct PendingCell {
    size_t event;
    int32_t row, col;
  };
  std::vector<PendingCell> pending_cells;
  bool robots_after_events = false;
  std::string key, sub;
  // A field given twice would be read against the other copy's workspace
  // or robot count (cells and ids are checked as they are read), so it is
  // refused rather than last-one-wins.
  std::vector<std::string> seen;
  json.begin_object();
  while (json.next_key(key)) {
    if (key == "format" || key == "workspace" || key == "initial" || key == "target" ||
        key == "robots" || key == "makespan" || key == "events") {
      if (std::find(seen.begin(), seen.end(), key) != seen.end())
        json.fail(fmt::format("\"{}\" appears twice", key));
      seen.push_back(key);
    }
    if (key == "format") {
      format = json.read_string();
      if (*format != kScheduleFormat)
        json.fail(
            fmt::format("unsupported format \"{}\", expected \"{}\"", *format, kScheduleFormat));
    } else if (key == "workspace") {
      json.begin_object();
      while (json.next_key(sub)) {
        if (sub == "rows")
          ws_rows = json.read_int(1, limits::kMaxInputSide * 4);
        else if (sub == "cols")
          ws_cols = json.read_int(1, limits::kMaxInputSide * 4);
        else
          json.skip_value();
      }
      if (!ws_rows) json.fail("missing required field \"rows\"");
      if (!ws_cols) json.fail("missing required field \"cols\"");
      if (*ws_rows * *ws_cols > limits::kMaxWorkspaceCells)
        json.fail(fmt::format("{}x{} is larger than the limit of {} cells", *ws_rows, *ws_cols,
                              limits::kMaxWorkspaceCells));
      grid = Grid{static_cast<int32_t>(*ws_rows), static_cast<int32_t>(*ws_cols)};
    } else if (key == "initial") {
      s.initial = read_matrix_json(json);
    } else if (key == "target") {
      have_target = true;
      s.target = read_matrix_json(json);
    } else if (key == "robots") {
      robots = json.read_int(0, limits::kMaxRobots);
    } else if (key == "makespan") {
      makespan = json.read_int(0, limits::kMaxMakespan);
    } else if (key == "events") {
      have_events = true;
      if (!robots) robots_after_events = true;
      json.begin_array();
      while (json.next_item()) {
        if (static_cast<int64_t>(s.events.size()) >= limits::kMaxScheduleEvents)
          json.fail(fmt::format("more than {} events", limits::kMaxScheduleEvents));
        ScheduleEvent e;
        json.begin_array();
        if (!json.next_item()) json.fail("expected [tick, robot, action, ...]");
        e.tick = json.read_int(0, limits::kMaxMakespan - 1);
        if (!json.next_item()) json.fail("missing robot");
        e.robot = static_cast<int32_t>(json.read_int(0, limits::kMaxRobots - 1));
        if (robots && e.robot >= *robots)
          json.fail(fmt::format("robot {} is outside [0, {}) robots", e.robot, *robots));
        if (!json.next_item()) json.fail("missing action");
        const std::string name = json.read_string();
        const auto action = parse_action_name(name);
        if (!action)
          json.fail(fmt::format(
              "unknown action \"{}\", expected enter, move, place, remove or exit", name));
        e.action = *action;
        if (e.action != RobotAction::Exit) {
          if (!json.next_item())
            json.fail(fmt::format("missing row; expected {}", event_shape(e.action)));
          const auto r = static_cast<int32_t>(json.read_int(0, limits::kMaxInputSide * 4));
          if (!json.next_item())
            json.fail(fmt::format("missing column; expected {}", event_shape(e.action)));
          const auto c = static_cast<int32_t>(json.read_int(0, limits::kMaxInputSide * 4));
          if (!grid) {
            pending_cells.push_back({s.events.size(), r, c});
          } else if (!grid->contains(r, c)) {
            json.fail(fmt::format("cell ({}, {}) is outside the {}x{} workspace", r, c, grid->rows,
                                  grid->cols));
          } else {
            e.cell = grid->index(r, c);
          }
          if (e.action == RobotAction::Enter) {
            if (!json.next_item())
              json.fail(fmt::format("missing carry flag; expected {}", event_shape(e.action)));
            e.carry = json.read_int(0, 1) == 1;
          }
        }
        if (json.next_item())
          json.fail(fmt::format("too many elements; expected {}", event_shape(e.action)));
        // The checker processes a tick at a time, so order is part of the format.
        if (!s.events.empty()) {
          const ScheduleEvent& p = s.events.back();
          if (e.tick == p.tick && e.robot == p.robot)
            json.fail(
                fmt::format("a second event for robot {} at tick {}; at most one per robot "
                            "per tick",
                            e.robot, e.tick));
          if (e.tick < p.tick || (e.tick == p.tick && e.robot < p.robot))
            json.fail(
                fmt::format("(tick {}, robot {}) comes after (tick {}, robot {}); events "
                            "must be sorted by tick, then robot",
                            e.tick, e.robot, p.tick, p.robot));
        }
        s.events.push_back(e);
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
  if (!grid) missing("workspace");
  if (!have_target) missing("target");
  if (!robots) missing("robots");
  if (!makespan) missing("makespan");
  if (!have_events) missing("events");
  auto bad = [&](std::string_view field, const std::string& msg) {
    throw InputError(source, fmt::format("{}: {}", field, msg));
  };
  s.workspace = *grid;
  s.robots = static_cast<int32_t>(*robots);
  s.makespan = *makespan;
  const Grid& g = s.workspace;
  auto check_size = [&](std::string_view field, const HeightMap& m) {
    if (m.rows() != g.rows || m.cols() != g.cols)
      bad(field,
          fmt::format("{}x{}, expected the {}x{} workspace", m.rows(), m.cols(), g.rows, g.cols));
  };
  if (s.initial) check_size("initial", *s.initial);
  check_size("target", s.target);
  for (const PendingCell& p : pending_cells) {
    if (!g.contains(p.row, p.col))
      bad(fmt::format("events[{}]", p.event),
          fmt::format("cell ({}, {}) is outside the {}x{} workspace", p.row, p.col, g.rows,
                      g.cols));
    s.events[p.event].cell = g.index(p.row, p.col);
  }
  if (robots_after_events)
    for (size_t i = 0; i < s.events.size(); ++i)
      if (s.events[i].robot >= s.robots)
        bad(fmt::format("events[{}]", i),
            fmt::format("robot {} is outside [0, {}) robots", s.events[i].robot, s.robots));
  return s;
}

Schedule read_schedule(const std::string& path) {
  const std::string text = read_file_limited(path, limits::kMaxScheduleBytes);
  return parse_schedule(text, path == "-" ? "<stdin>" : path);
}

}  // namespace termes
