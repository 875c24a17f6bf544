#include "termes/dds/Convert.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "termes/core/Limits.hpp"

namespace termes::dds {
namespace {

namespace health = wire::RobotState_Constants;
namespace kind = wire::Assignment_Constants;
namespace status = wire::ActionResult_Constants;

static_assert(kind::ACTION_ENTER == static_cast<uint8_t>(RobotAction::Enter));
static_assert(kind::ACTION_MOVE == static_cast<uint8_t>(RobotAction::Move));
static_assert(kind::ACTION_PLACE == static_cast<uint8_t>(RobotAction::Place));
static_assert(kind::ACTION_REMOVE == static_cast<uint8_t>(RobotAction::Remove));
static_assert(kind::ACTION_EXIT == static_cast<uint8_t>(RobotAction::Exit));
static_assert(health::HEALTH_OK == static_cast<uint8_t>(RobotHealth::Ok));
static_assert(health::HEALTH_DEGRADED == static_cast<uint8_t>(RobotHealth::Degraded));
static_assert(health::HEALTH_FAILED == static_cast<uint8_t>(RobotHealth::Failed));
static_assert(status::STATUS_DONE == static_cast<uint8_t>(ActionStatus::Done));
static_assert(status::STATUS_FAILED == static_cast<uint8_t>(ActionStatus::Failed));

/// A refusal of a `type` sample: "type: problem".
template <class T>
Decoded<T> refuse(std::string_view type, const std::string& problem) {
  return Decoded<T>::failure(fmt::format("{}: {}", type, problem));
}

/// Empty if `robot` is a robot id schedules allow.
std::string robot_problem(int32_t robot) {
  if (robot >= 0 && robot < limits::kMaxRobots) return {};
  return fmt::format("robot_id {} is outside [0, {})", robot, limits::kMaxRobots);
}

std::string sequence_problem(uint64_t sequence) {
  if (sequence <= limits::kMaxSequence) return {};
  return fmt::format("sequence_number {} is above the limit {}", sequence, limits::kMaxSequence);
}

std::string cell_problem(const Grid& grid, int32_t row, int32_t col) {
  if (grid.contains(row, col)) return {};
  return fmt::format("cell ({}, {}) is outside the {}x{} workspace", row, col, grid.rows,
                     grid.cols);
}

std::string height_problem(int32_t height) {
  if (height >= 0 && height <= limits::kMaxHeight) return {};
  return fmt::format("height {} is outside [0, {}]", height, limits::kMaxHeight);
}

uint8_t action_code(const std::optional<RobotAction>& action) {
  return action ? static_cast<uint8_t>(*action) : kind::ACTION_WAIT;
}

/// The action `code` names (nullopt = wait), or a refusal.
Decoded<std::optional<RobotAction>> action_of(uint8_t code) {
  if (code == kind::ACTION_WAIT) return std::optional<RobotAction>{};
  if (code > kind::ACTION_EXIT) {
    return Decoded<std::optional<RobotAction>>::failure(fmt::format(
        "action {} is not one of enter 0, move 1, place 2, remove 3, exit 4, wait 5", code));
  }
  return std::optional<RobotAction>{static_cast<RobotAction>(code)};
}

/// The cell an action names: one inside the grid for enter, move, place and
/// remove; none, spelled (-1, -1), for exit and wait.
Decoded<int32_t> action_cell(const std::optional<RobotAction>& action, int32_t row, int32_t col,
                             const Grid& grid) {
  if (!action || *action == RobotAction::Exit) {
    if (row == -1 && col == -1) return -1;
    return Decoded<int32_t>::failure(fmt::format("{} names cell ({}, {}); it takes none, (-1, -1)",
                                                 action ? "exit" : "wait", row, col));
  }
  if (auto p = cell_problem(grid, row, col); !p.empty()) return Decoded<int32_t>::failure(p);
  return grid.index(row, col);
}

int32_t row_of(const Grid& grid, int32_t cell) { return cell < 0 ? -1 : grid.row(cell); }
int32_t col_of(const Grid& grid, int32_t cell) { return cell < 0 ? -1 : grid.col(cell); }

}  // namespace

// ---- RobotState_ ----

wire::RobotState_ to_wire(const RobotStatus& status, const Grid& grid) {
  wire::RobotState_ m;
  m.robot_id(status.robot);
  m.sequence_number(status.sequence);
  m.on_grid(status.on_grid());
  m.row(row_of(grid, status.cell));
  m.col(col_of(grid, status.cell));
  m.height(status.on_grid() ? status.height : 0);
  m.carrying(status.carrying);
  m.health(static_cast<uint8_t>(status.health));
  m.stamp_ns(status.stamp_ns);
  m.executing_sequence(status.executing);
  return m;
}

Decoded<RobotStatus> from_wire(const wire::RobotState_& m, const Grid& grid) {
  constexpr std::string_view type = "RobotState_";
  if (auto p = robot_problem(m.robot_id()); !p.empty()) return refuse<RobotStatus>(type, p);
  if (auto p = sequence_problem(m.sequence_number()); !p.empty())
    return refuse<RobotStatus>(type, p);
  if (m.health() > health::HEALTH_FAILED) {
    return refuse<RobotStatus>(
        type, fmt::format("health {} is not one of ok 0, degraded 1, failed 2", m.health()));
  }
  if (m.stamp_ns() < 0)
    return refuse<RobotStatus>(type, fmt::format("stamp_ns {} is negative", m.stamp_ns()));
  if (m.executing_sequence() != 0 && m.executing_sequence() <= m.sequence_number()) {
    return refuse<RobotStatus>(
        type, fmt::format("executing_sequence {} is not above sequence_number {}, the last it "
                          "executed",
                          m.executing_sequence(), m.sequence_number()));
  }
  if (m.executing_sequence() > limits::kMaxSequence) {
    return refuse<RobotStatus>(type, fmt::format("executing_sequence {} is above the limit {}",
                                                 m.executing_sequence(), limits::kMaxSequence));
  }
  RobotStatus s;
  s.robot = m.robot_id();
  s.sequence = m.sequence_number();
  s.carrying = m.carrying();
  s.health = static_cast<RobotHealth>(m.health());
  s.stamp_ns = m.stamp_ns();
  s.executing = m.executing_sequence();
  if (m.on_grid()) {
    if (auto p = cell_problem(grid, m.row(), m.col()); !p.empty())
      return refuse<RobotStatus>(type, p);
    if (auto p = height_problem(m.height()); !p.empty()) return refuse<RobotStatus>(type, p);
    s.cell = grid.index(m.row(), m.col());
    s.height = m.height();
  } else if (m.row() != -1 || m.col() != -1 || m.height() != 0) {
    return refuse<RobotStatus>(
        type,
        fmt::format("off-grid robot at cell ({}, {}) height {}; off-grid is (-1, -1) height 0",
                    m.row(), m.col(), m.height()));
  }
  return s;
}

// ---- Assignment_ ----

wire::Assignment_ to_wire(const Assignment& a, const Grid& grid) {
  wire::Assignment_ m;
  m.robot_id(a.robot);
  m.sequence_number(a.sequence);
  m.action(action_code(a.action));
  m.row(row_of(grid, a.cell));
  m.col(col_of(grid, a.cell));
  m.carry(a.carry && a.action == RobotAction::Enter);
  m.tick(a.tick);
  m.tick_robots(a.tick_robots);
  return m;
}

Decoded<Assignment> from_wire(const wire::Assignment_& m, const Grid& grid) {
  constexpr std::string_view type = "Assignment_";
  if (auto p = robot_problem(m.robot_id()); !p.empty()) return refuse<Assignment>(type, p);
  if (auto p = sequence_problem(m.sequence_number()); !p.empty())
    return refuse<Assignment>(type, p);
  if (m.sequence_number() == 0)
    return refuse<Assignment>(type, "sequence_number 0; they start at 1");
  if (m.tick() < 0 || m.tick() > limits::kMaxMakespan) {
    return refuse<Assignment>(
        type, fmt::format("tick {} is outside [0, {}]", m.tick(), limits::kMaxMakespan));
  }
  const auto action = action_of(m.action());
  if (!action) return refuse<Assignment>(type, action.error());
  const auto cell = action_cell(*action, m.row(), m.col(), grid);
  if (!cell) return refuse<Assignment>(type, cell.error());
  if (m.carry() && *action != RobotAction::Enter) {
    return refuse<Assignment>(type, "carry is set on an action other than enter");
  }
  if (m.tick_robots() < 1 || m.tick_robots() > limits::kMaxRobots) {
    return refuse<Assignment>(type, fmt::format("tick_robots {} is outside [1, {}]",
                                                m.tick_robots(), limits::kMaxRobots));
  }
  Assignment a;
  a.robot = m.robot_id();
  a.sequence = m.sequence_number();
  a.tick = m.tick();
  a.action = *action;
  a.cell = *cell;
  a.carry = m.carry();
  a.tick_robots = m.tick_robots();
  return a;
}

// ---- ActionResult_ ----

wire::ActionResult_ to_wire(const ActionResult& r, const Grid& grid) {
  wire::ActionResult_ m;
  m.robot_id(r.robot);
  m.sequence_number(r.sequence);
  m.status(static_cast<uint8_t>(r.status));
  m.action(action_code(r.action));
  m.row(row_of(grid, r.cell));
  m.col(col_of(grid, r.cell));
  return m;
}

Decoded<ActionResult> from_wire(const wire::ActionResult_& m, const Grid& grid) {
  constexpr std::string_view type = "ActionResult_";
  if (auto p = robot_problem(m.robot_id()); !p.empty()) return refuse<ActionResult>(type, p);
  if (auto p = sequence_problem(m.sequence_number()); !p.empty())
    return refuse<ActionResult>(type, p);
  if (m.sequence_number() == 0)
    return refuse<ActionResult>(type, "sequence_number 0; they start at 1");
  if (m.status() > status::STATUS_FAILED) {
    return refuse<ActionResult>(
        type, fmt::format("status {} is not one of done 0, failed 1", m.status()));
  }
  const auto action = action_of(m.action());
  if (!action) return refuse<ActionResult>(type, action.error());
  const auto cell = action_cell(*action, m.row(), m.col(), grid);
  if (!cell) return refuse<ActionResult>(type, cell.error());
  ActionResult r;
  r.robot = m.robot_id();
  r.sequence = m.sequence_number();
  r.status = static_cast<ActionStatus>(m.status());
  r.action = *action;
  r.cell = *cell;
  return r;
}

// ---- WorldState_ ----

wire::WorldState_ to_wire(const WorldSnapshot& w) {
  const Grid grid = grid_of(w.heights);
  wire::WorldState_ m;
  m.world_id(w.world);
  m.rows(grid.rows);
  m.cols(grid.cols);
  m.heights().assign(w.heights.data(), w.heights.data() + w.heights.size());
  m.version(w.version);
  if (w.last_change) {
    m.change_robot_id(w.last_change->robot);
    m.change_row(grid.row(w.last_change->cell));
    m.change_col(grid.col(w.last_change->cell));
    m.change_delta(w.last_change->delta);
  } else {
    m.change_robot_id(-1);
    m.change_row(-1);
    m.change_col(-1);
    m.change_delta(0);
  }
  m.tick(w.tick);
  m.rejected(w.rejected);
  m.pending(w.pending);
  for (const WorldRobot& r : w.robots) {
    m.robot_ids().push_back(r.robot);
    m.robot_rows().push_back(row_of(grid, r.cell));
    m.robot_cols().push_back(col_of(grid, r.cell));
    m.robot_carrying().push_back(r.carrying);
    m.robot_sequences().push_back(r.sequence);
  }
  m.changes(w.changes);
  return m;
}

Decoded<WorldSnapshot> from_wire(const wire::WorldState_& m) {
  constexpr std::string_view type = "WorldState_";
  if (m.world_id() < 0)
    return refuse<WorldSnapshot>(type, fmt::format("world_id {} is negative", m.world_id()));
  const int64_t cells = int64_t{m.rows()} * m.cols();
  if (m.rows() < 1 || m.cols() < 1 || cells > limits::kMaxWorkspaceCells) {
    return refuse<WorldSnapshot>(
        type, fmt::format("a {}x{} workspace; sides must be positive and the cells at most {}",
                          m.rows(), m.cols(), limits::kMaxWorkspaceCells));
  }
  if (static_cast<int64_t>(m.heights().size()) != cells) {
    return refuse<WorldSnapshot>(type, fmt::format("{} heights for a {}x{} workspace; expected {}",
                                                   m.heights().size(), m.rows(), m.cols(), cells));
  }
  const Grid grid{m.rows(), m.cols()};
  for (size_t i = 0; i < m.heights().size(); ++i) {
    const int32_t h = m.heights()[i];
    if (auto p = height_problem(h); !p.empty()) {
      const auto cell = static_cast<int32_t>(i);
      return refuse<WorldSnapshot>(
          type, fmt::format("cell ({}, {}): {}", grid.row(cell), grid.col(cell), p));
    }
  }
  WorldSnapshot w;
  w.world = m.world_id();
  w.version = m.version();
  if (m.version() == 0) {
    if (m.change_robot_id() != -1 || m.change_row() != -1 || m.change_col() != -1 ||
        m.change_delta() != 0) {
      return refuse<WorldSnapshot>(
          type, "version 0 names a change; the start has none (robot, row, col -1, delta 0)");
    }
  } else {
    if (auto p = robot_problem(m.change_robot_id()); !p.empty()) {
      return refuse<WorldSnapshot>(type, "change_" + p);
    }
    if (auto p = cell_problem(grid, m.change_row(), m.change_col()); !p.empty()) {
      return refuse<WorldSnapshot>(type, "change " + p);
    }
    if (m.change_delta() != 1 && m.change_delta() != -1) {
      return refuse<WorldSnapshot>(
          type, fmt::format("change_delta {} is neither +1 nor -1", m.change_delta()));
    }
    const int32_t cell = grid.index(m.change_row(), m.change_col());
    if (m.change_delta() == 1 && m.heights()[static_cast<size_t>(cell)] < 1) {
      return refuse<WorldSnapshot>(
          type, fmt::format("a block was placed on ({}, {}), but its height is 0", m.change_row(),
                            m.change_col()));
    }
    w.last_change = WorldChange{m.change_robot_id(), cell, m.change_delta()};
  }
  if (m.tick() < 0 || m.tick() > limits::kMaxMakespan) {
    return refuse<WorldSnapshot>(
        type, fmt::format("tick {} is outside [0, {}]", m.tick(), limits::kMaxMakespan));
  }
  if (m.pending() < 0 || m.pending() > limits::kMaxRobots) {
    return refuse<WorldSnapshot>(
        type, fmt::format("pending {} is outside [0, {}]", m.pending(), limits::kMaxRobots));
  }
  w.tick = m.tick();
  w.rejected = m.rejected();
  w.pending = m.pending();
  const size_t robots = m.robot_ids().size();
  if (m.robot_rows().size() != robots || m.robot_cols().size() != robots ||
      m.robot_carrying().size() != robots || m.robot_sequences().size() != robots) {
    return refuse<WorldSnapshot>(
        type, fmt::format("robot sequences of different lengths: {} ids, {} rows, {} cols, {} "
                          "carrying, {} sequences",
                          robots, m.robot_rows().size(), m.robot_cols().size(),
                          m.robot_carrying().size(), m.robot_sequences().size()));
  }
  if (robots > static_cast<size_t>(limits::kMaxRobots)) {
    return refuse<WorldSnapshot>(type,
                                 fmt::format("{} robots; at most {}", robots, limits::kMaxRobots));
  }
  w.robots.reserve(robots);
  std::vector<bool> occupied(static_cast<size_t>(cells), false);
  for (size_t i = 0; i < robots; ++i) {
    WorldRobot r;
    r.robot = m.robot_ids()[i];
    if (auto p = robot_problem(r.robot); !p.empty()) return refuse<WorldSnapshot>(type, p);
    if (!w.robots.empty() && r.robot <= w.robots.back().robot) {
      return refuse<WorldSnapshot>(
          type, fmt::format("robot_ids are not strictly increasing at robot {}", r.robot));
    }
    const int32_t row = m.robot_rows()[i], col = m.robot_cols()[i];
    if (row != -1 || col != -1) {
      if (auto p = cell_problem(grid, row, col); !p.empty())
        return refuse<WorldSnapshot>(type, fmt::format("robot {}: {}", r.robot, p));
      r.cell = grid.index(row, col);
      if (occupied[static_cast<size_t>(r.cell)]) {
        return refuse<WorldSnapshot>(
            type, fmt::format("robot {} stands on ({}, {}), which another robot occupies", r.robot,
                              row, col));
      }
      occupied[static_cast<size_t>(r.cell)] = true;
    }
    r.carrying = m.robot_carrying()[i];
    r.sequence = m.robot_sequences()[i];
    if (auto p = sequence_problem(r.sequence); !p.empty())
      return refuse<WorldSnapshot>(type, fmt::format("robot {}: {}", r.robot, p));
    w.robots.push_back(r);
  }
  if (!m.changes().empty() && static_cast<int64_t>(m.changes().size()) != cells) {
    return refuse<WorldSnapshot>(type, fmt::format("{} change counts for a {}x{} workspace; "
                                                   "expected {} or none",
                                                   m.changes().size(), m.rows(), m.cols(), cells));
  }
  w.changes = m.changes();
  w.heights.resize(m.rows(), m.cols());
  std::copy(m.heights().begin(), m.heights().end(), w.heights.data());
  return w;
}

// ---- BuildProgress_ ----

wire::BuildProgress_ to_wire(const BuildProgress& p) {
  wire::BuildProgress_ m;
  m.coordinator_id(p.coordinator);
  m.operations_done(p.operations_done);
  m.operations_total(p.operations_total);
  m.tick(p.tick);
  m.robots_active(p.robots_active);
  m.reassignments(p.reassignments);
  m.finished(p.finished);
  return m;
}

Decoded<BuildProgress> from_wire(const wire::BuildProgress_& m) {
  constexpr std::string_view type = "BuildProgress_";
  if (m.coordinator_id() < 0) {
    return refuse<BuildProgress>(type,
                                 fmt::format("coordinator_id {} is negative", m.coordinator_id()));
  }
  if (m.operations_total() < 0 || m.operations_total() > limits::kMaxPlanActions) {
    return refuse<BuildProgress>(type, fmt::format("operations_total {} is outside [0, {}]",
                                                   m.operations_total(), limits::kMaxPlanActions));
  }
  if (m.operations_done() < 0 || m.operations_done() > m.operations_total()) {
    return refuse<BuildProgress>(
        type, fmt::format("operations_done {} is outside [0, operations_total {}]",
                          m.operations_done(), m.operations_total()));
  }
  if (m.tick() < 0 || m.tick() > limits::kMaxMakespan) {
    return refuse<BuildProgress>(
        type, fmt::format("tick {} is outside [0, {}]", m.tick(), limits::kMaxMakespan));
  }
  if (m.robots_active() < 0 || m.robots_active() > limits::kMaxRobots) {
    return refuse<BuildProgress>(type, fmt::format("robots_active {} is outside [0, {}]",
                                                   m.robots_active(), limits::kMaxRobots));
  }
  if (m.reassignments() < 0) {
    return refuse<BuildProgress>(type,
                                 fmt::format("reassignments {} is negative", m.reassignments()));
  }
  return BuildProgress{m.coordinator_id(), m.operations_done(), m.operations_total(), m.tick(),
                       m.robots_active(),  m.reassignments(),   m.finished()};
}

// ---- CoordinatorPresence_ ----

wire::CoordinatorPresence_ to_wire(const CoordinatorPresence& p) {
  wire::CoordinatorPresence_ m;
  m.instance(p.instance);
  m.started_ns(p.started_ns);
  m.assigning(p.assigning);
  m.coordinator_id(p.coordinator);
  m.pid(p.pid);
  m.host(p.host.substr(0, CoordinatorPresence::kMaxHostName));
  return m;
}

Decoded<CoordinatorPresence> from_wire(const wire::CoordinatorPresence_& m) {
  constexpr std::string_view type = "CoordinatorPresence_";
  if (m.instance() == 0) return refuse<CoordinatorPresence>(type, "instance 0; it is never 0");
  if (m.started_ns() < 0) {
    return refuse<CoordinatorPresence>(type,
                                       fmt::format("started_ns {} is negative", m.started_ns()));
  }
  if (m.coordinator_id() < 0) {
    return refuse<CoordinatorPresence>(
        type, fmt::format("coordinator_id {} is negative", m.coordinator_id()));
  }
  if (m.pid() < 0)
    return refuse<CoordinatorPresence>(type, fmt::format("pid {} is negative", m.pid()));
  if (m.host().size() > CoordinatorPresence::kMaxHostName) {
    return refuse<CoordinatorPresence>(
        type, fmt::format("host is {} characters long, over {}", m.host().size(),
                          CoordinatorPresence::kMaxHostName));
  }
  if (m.host().find_first_of(std::string_view("\0\n\r", 3)) != std::string::npos)
    return refuse<CoordinatorPresence>(type, "host holds a NUL or a line break");
  return CoordinatorPresence{.instance = m.instance(),
                             .started_ns = m.started_ns(),
                             .assigning = m.assigning(),
                             .coordinator = m.coordinator_id(),
                             .pid = m.pid(),
                             .host = m.host()};
}

}  // namespace termes::dds
