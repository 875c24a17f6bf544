#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "termes/core/HeightMap.hpp"

namespace termes {

/// A block operation: add one block on a cell, or remove one from it.
enum class Op : int8_t { Add, Remove };

/// One step of a plan. Without an explicit route the robot walks the tree
/// path from S to parent(cell) and stands there; with one it walks the route
/// (boundary cell first, standing cell last; empty = stand outside at S).
/// A `carry` action is an add made with the block the previous action
/// removed: its route starts at the previous standing cell instead of the
/// boundary, and the robot never goes back to the reservoir in between.
struct Action {
  Op op = Op::Add;
  int32_t cell = 0;
  int32_t route_offset = -1;  ///< into Plan::route_cells; -1 = implicit tree route
  int32_t route_length = 0;
  bool carry = false;

  bool has_route() const { return route_offset >= 0; }
};

/// A single-robot construction plan: the contents of a `termes-plan/1` file.
/// All cells are linear workspace indices (see Grid).
struct Plan {
  std::string tree;        ///< name of the strategy that made it
  HeightMap input;         ///< the user's structure, A x B
  Grid workspace;          ///< L x W
  int32_t row_offset = 0;  ///< input (i, j) is workspace (i + row_offset, j + col_offset)
  int32_t col_offset = 0;
  std::vector<int32_t> parent;       ///< per workspace cell; kReservoir = S
  std::optional<HeightMap> initial;  ///< start state in workspace coordinates; empty if absent
  std::vector<Action> actions;
  std::vector<int32_t> route_cells;  ///< pool that explicit routes index into
  int64_t lower_bound = 0;           ///< best known lower bound on operations

  int64_t adds() const;
  int64_t removes() const;
  int64_t operations() const { return static_cast<int64_t>(actions.size()); }
  /// The input embedded in the workspace: the heights the plan must end with.
  HeightMap target() const;
  /// The heights the plan starts from: `initial`, or all zeros.
  HeightMap start() const;
  std::span<const int32_t> route(const Action& a) const {
    return {route_cells.data() + a.route_offset, static_cast<size_t>(a.route_length)};
  }
  /// Appends an action with an explicit route.
  void add_routed(Op op, int32_t cell, std::span<const int32_t> route);
};

/// Embeds `input` into a rows x cols zero matrix at the given offsets.
HeightMap embed(const HeightMap& input, int32_t rows, int32_t cols, int32_t row_offset,
                int32_t col_offset);

}  // namespace termes
