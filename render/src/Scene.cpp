#include "termes/render/Scene.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "termes/core/InputError.hpp"
#include "termes/core/Limits.hpp"

namespace termes::render {

int64_t Scene::temporary_blocks() const {
  return (heights - target).cwiseMax(0).cast<int64_t>().sum();
}

namespace {

// Applies one block operation to `h`, refusing what no legal plan or
// schedule can do (the checkers say why; the picture only must not lie).
void apply_op(HeightMap& h, int32_t cell, bool add, const std::string& name,
              const std::string& what) {
  int32_t& v = h.data()[cell];
  if (add) {
    if (v >= limits::kMaxHeight)
      throw InputError(
          name, fmt::format("{} builds past the height limit of {}", what, limits::kMaxHeight));
    ++v;
  } else {
    if (v <= 0) throw InputError(name, fmt::format("{} removes a block from an empty cell", what));
    --v;
  }
}

// The off-grid square next to boundary cell (r, c), where a robot stands
// when it acts on that cell from outside.
bool outside_square(const Grid& g, int32_t cell, int32_t& r, int32_t& c) {
  r = g.row(cell);
  c = g.col(cell);
  if (r == 0)
    r = -1;
  else if (c == 0)
    c = -1;
  else if (r == g.rows - 1)
    r = g.rows;
  else if (c == g.cols - 1)
    c = g.cols;
  else
    return false;
  return true;
}

}  // namespace

Scene scene_from_structure(const HeightMap& heights, const std::string& name) {
  Scene s;
  s.kind = SceneKind::Structure;
  s.name = name;
  s.heights = heights;
  s.target = heights;
  s.input_rows = static_cast<int32_t>(heights.rows());
  s.input_cols = static_cast<int32_t>(heights.cols());
  s.operations_total = sum_of_heights(heights);
  return s;
}

Scene scene_from_plan(const Plan& plan, std::optional<int64_t> at, const std::string& name) {
  const int64_t total = plan.operations();
  const int64_t step = at.value_or(total);
  if (step < 0 || step > total)
    throw InputError(name, fmt::format("--at {} is outside the plan's 0..{} actions", step, total));
  const Grid& g = plan.workspace;
  Scene s;
  s.kind = SceneKind::Plan;
  s.name = name;
  s.heights = plan.start();
  s.target = plan.target();
  if (static_cast<int64_t>(plan.parent.size()) == int64_t{g.cells()}) s.parent = plan.parent;
  s.tree = plan.tree;
  s.input_row = plan.row_offset;
  s.input_col = plan.col_offset;
  s.input_rows = static_cast<int32_t>(plan.input.rows());
  s.input_cols = static_cast<int32_t>(plan.input.cols());
  s.step = step;
  s.steps = total;
  s.operations_total = total;
  for (int64_t i = 0; i < step; ++i) {
    const Action& a = plan.actions[static_cast<size_t>(i)];
    apply_op(s.heights, a.cell, a.op == Op::Add, name, fmt::format("action {}", i));
    (a.op == Op::Add ? s.adds : s.removes) += 1;
  }
  if (step > 0) {
    const Action& a = plan.actions[static_cast<size_t>(step - 1)];
    s.last_cell = a.cell;
    int32_t stand = kReservoir;
    if (a.has_route()) {
      const auto route = plan.route(a);
      if (!route.empty()) stand = route.back();
    } else if (!s.parent.empty()) {
      stand = s.parent[static_cast<size_t>(a.cell)];
    }
    RobotMark robot;
    robot.carrying = a.op == Op::Remove;
    if (stand != kReservoir) {
      robot.place = RobotPlace::Cell;
      robot.row = g.row(stand);
      robot.col = g.col(stand);
    } else if (outside_square(g, a.cell, robot.row, robot.col)) {
      robot.place = RobotPlace::Outside;
    }
    s.robots.push_back(robot);
  }
  return s;
}

Scene scene_from_schedule(const Schedule& schedule, std::optional<int64_t> at,
                          const std::string& name) {
  const int64_t step = at.value_or(schedule.makespan);
  if (step < 0 || step > schedule.makespan)
    throw InputError(name, fmt::format("--at {} is outside the schedule's ticks 0..{}", step,
                                       schedule.makespan));
  const Grid& g = schedule.workspace;
  Scene s;
  s.kind = SceneKind::Schedule;
  s.name = name;
  s.heights = schedule.start();
  s.target = schedule.target;
  s.input_rows = g.rows;
  s.input_cols = g.cols;
  s.step = step;
  s.steps = schedule.makespan;
  s.operations_total = schedule.operations();
  std::vector<int32_t> cell(static_cast<size_t>(schedule.robots), -1);
  std::vector<char> carrying(static_cast<size_t>(schedule.robots), 0);
  for (const ScheduleEvent& e : schedule.events) {
    if (e.tick >= step) break;
    const auto k = static_cast<size_t>(e.robot);
    if (k >= cell.size())
      throw InputError(name, fmt::format("tick {}: robot {} is outside [0, {})", e.tick, e.robot,
                                         schedule.robots));
    switch (e.action) {
      case RobotAction::Enter:
        cell[k] = e.cell;
        carrying[k] = e.carry;
        break;
      case RobotAction::Move: cell[k] = e.cell; break;
      case RobotAction::Exit:
        cell[k] = -1;
        carrying[k] = 0;
        break;
      case RobotAction::Place:
      case RobotAction::Remove: {
        const bool add = e.action == RobotAction::Place;
        apply_op(s.heights, e.cell, add, name, fmt::format("tick {} robot {}", e.tick, e.robot));
        (add ? s.adds : s.removes) += 1;
        s.last_cell = e.cell;
        // From the reservoir side the reservoir supplies or takes the block.
        if (cell[k] >= 0) carrying[k] = add ? 0 : 1;
        break;
      }
    }
  }
  s.robots.reserve(cell.size());
  for (size_t k = 0; k < cell.size(); ++k) {
    RobotMark m;
    m.id = static_cast<int32_t>(k);
    m.carrying = carrying[k] != 0;
    if (cell[k] >= 0) {
      m.place = RobotPlace::Cell;
      m.row = g.row(cell[k]);
      m.col = g.col(cell[k]);
    }
    s.robots.push_back(m);
  }
  return s;
}

std::string robot_colour(int32_t id) {
  // Golden-angle hues, so that neighbouring ids differ most; HSL(h, 65%, 45%).
  const double h = std::fmod(id * 137.508, 360.0) / 60.0;
  const double l = 0.45, sat = 0.65;
  const double chroma = (1 - std::abs(2 * l - 1)) * sat;
  const double x = chroma * (1 - std::abs(std::fmod(h, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0: r = chroma, g = x; break;
    case 1: r = x, g = chroma; break;
    case 2: g = chroma, b = x; break;
    case 3: g = x, b = chroma; break;
    case 4: r = x, b = chroma; break;
    default: r = chroma, b = x; break;
  }
  const double m = l - chroma / 2;
  auto byte = [&](double v) { return static_cast<int>(std::lround((v + m) * 255)); };
  return fmt::format("#{:02x}{:02x}{:02x}", byte(r), byte(g), byte(b));
}

}  // namespace termes::render
