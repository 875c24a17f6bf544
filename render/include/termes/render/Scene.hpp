#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "termes/core/HeightMap.hpp"
#include "termes/core/Plan.hpp"
#include "termes/core/Schedule.hpp"

namespace termes::render {

/// What a picture was made from.
enum class SceneKind : int8_t { Structure, Plan, Schedule };

/// Where a robot is drawn.
enum class RobotPlace : int8_t {
  Reservoir,  ///< off the grid, in the reservoir: drawn in the reservoir strip
  Cell,       ///< standing on grid cell (row, col)
  Outside,    ///< standing at ground level just outside the grid, on the
              ///< off-grid square (row, col) next to a boundary cell
};

/// One robot in a scene.
struct RobotMark {
  int32_t id = 0;
  RobotPlace place = RobotPlace::Reservoir;
  int32_t row = -1;
  int32_t col = -1;
  bool carrying = false;
};

/// Everything a picture shows: the heights at one moment, the goal they are
/// measured against, the spanning tree if there is one, and the robots.
struct Scene {
  SceneKind kind = SceneKind::Structure;
  std::string name;   ///< what it was read from, for the title
  HeightMap heights;  ///< the heights now, rows x cols
  /// The goal heights. A block above its cell's goal height is temporary
  /// (part of a ramp, to be taken down again); the others are goal blocks.
  HeightMap target;
  std::vector<int32_t> parent;  ///< spanning tree per cell (kReservoir = S); empty: none
  std::string tree;             ///< the plan's strategy name
  /// The user's input inside the workspace (plans): rows x cols at an offset.
  int32_t input_row = 0;
  int32_t input_col = 0;
  int32_t input_rows = 0;
  int32_t input_cols = 0;
  std::vector<RobotMark> robots;
  int64_t step = 0;   ///< actions (plan) or ticks (schedule) replayed
  int64_t steps = 0;  ///< all the actions (plan) or the makespan (schedule)
  int64_t adds = 0;   ///< operations so far: blocks placed
  int64_t removes = 0;
  int64_t operations_total = 0;  ///< of the whole plan or schedule
  /// The cell the last replayed operation acted on (-1: none).
  int32_t last_cell = -1;

  int32_t rows() const { return static_cast<int32_t>(heights.rows()); }
  int32_t cols() const { return static_cast<int32_t>(heights.cols()); }
  /// Blocks above their cell's goal height, over the whole grid.
  int64_t temporary_blocks() const;
};

/// A finished structure: every block a goal block, no tree, no robots.
Scene scene_from_structure(const HeightMap& heights, const std::string& name);

/// A plan after `at` of its actions (all of them when absent), drawn on its
/// workspace with its parent array. Where actions have been done, the robot
/// is shown where it stood for the last one, carrying the block if that was
/// a removal. Throws InputError naming `name` if `at` is outside
/// [0, operations] or an action removes from an empty cell or builds past
/// the height limit (`termes check` says why such a plan is illegal).
Scene scene_from_plan(const Plan& plan, std::optional<int64_t> at, const std::string& name);

/// A schedule at tick `at` (the makespan when absent): the heights and the
/// robots after every event of ticks 0..at-1. Tick 0 is the start state.
/// Throws InputError naming `name` if `at` is outside [0, makespan] or an
/// event removes from an empty cell or builds past the height limit.
Scene scene_from_schedule(const Schedule& schedule, std::optional<int64_t> at,
                          const std::string& name);

/// The colour a robot is drawn in, "#rrggbb": evenly spread hues by id
/// (the replay page uses the same rule).
std::string robot_colour(int32_t id);

}  // namespace termes::render
