#pragma once
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "termes/core/HeightMap.hpp"

namespace termes::sim {

/// The physical rules of the TERMES world, and nothing else: how a robot may
/// climb, where it may enter, and when it may place or take a block. Shared
/// by every checker; knows nothing of trees or plans.
struct WorldRules {
  /// Highest boundary cell a robot can step onto from the ground outside.
  static constexpr int32_t kMaxEntryHeight = 1;

  static bool can_step(int32_t from_height, int32_t to_height) {
    return std::abs(from_height - to_height) <= 1;
  }
  static bool can_enter(int32_t boundary_height) { return boundary_height <= kMaxEntryHeight; }
  /// A block goes onto a neighbour level with the robot's own cell.
  static bool can_add(int32_t stand_height, int32_t target_height) {
    return stand_height == target_height;
  }
  /// A block comes off a neighbour one above the robot's own cell.
  static bool can_remove(int32_t stand_height, int32_t target_height) {
    return target_height >= 1 && stand_height == target_height - 1;
  }
};

/// Cells a robot can reach from outside on the given heights, by
/// breadth-first search: entry at boundary cells of height <= 1, then steps
/// of at most one block up or down.
std::vector<bool> reachable_cells(const Grid& grid, const int32_t* heights);

}  // namespace termes::sim
