#include "termes/core/Plan.hpp"

#include <algorithm>
#include <climits>
#include <stdexcept>

namespace termes {

int64_t Plan::adds() const {
  return std::count_if(actions.begin(), actions.end(),
                       [](const Action& a) { return a.op == Op::Add; });
}

int64_t Plan::removes() const { return operations() - adds(); }

HeightMap embed(const HeightMap& input, int32_t rows, int32_t cols, int32_t row_offset,
                int32_t col_offset) {
  HeightMap out = HeightMap::Zero(rows, cols);
  out.block(row_offset, col_offset, input.rows(), input.cols()) = input;
  return out;
}

HeightMap Plan::target() const {
  return embed(input, workspace.rows, workspace.cols, row_offset, col_offset);
}

HeightMap Plan::start() const {
  if (initial) return *initial;
  return HeightMap::Zero(workspace.rows, workspace.cols);
}

void Plan::add_routed(Op op, int32_t cell, std::span<const int32_t> route) {
  if (route_cells.size() + route.size() > static_cast<size_t>(INT32_MAX))
    throw std::length_error("plan: more than 2^31 route cells");
  Action a;
  a.op = op;
  a.cell = cell;
  a.route_offset = static_cast<int32_t>(route_cells.size());
  a.route_length = static_cast<int32_t>(route.size());
  route_cells.insert(route_cells.end(), route.begin(), route.end());
  actions.push_back(a);
}

}  // namespace termes
