#include "termes/planner/Workspace.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "termes/core/InputError.hpp"
#include "termes/core/Limits.hpp"
#include "termes/core/Plan.hpp"

namespace termes::planner {

Workspace compute_workspace(const HeightMap& input) {
  const auto A = static_cast<int64_t>(input.rows()), B = static_cast<int64_t>(input.cols());
  int64_t top = 0, left = 0, bottom = A - 1, right = B - 1;
  for (int64_t i = 0; i < A; ++i) {
    for (int64_t j = 0; j < B; ++j) {
      const int64_t pad = std::max<int64_t>(input(i, j) - 1, 0);
      top = std::min(top, i - pad);
      bottom = std::max(bottom, i + pad);
      left = std::min(left, j - pad);
      right = std::max(right, j + pad);
    }
  }
  const int64_t rows = bottom - top + 1, cols = right - left + 1;
  if (rows * cols > limits::kMaxWorkspaceCells)
    throw InputError("structure",
                     fmt::format("the workspace would be {}x{} cells, above the limit of {}", rows,
                                 cols, limits::kMaxWorkspaceCells));
  Workspace ws;
  ws.grid = Grid{static_cast<int32_t>(rows), static_cast<int32_t>(cols)};
  ws.row_offset = static_cast<int32_t>(-top);
  ws.col_offset = static_cast<int32_t>(-left);
  ws.input = input;
  ws.target = embed(input, ws.grid.rows, ws.grid.cols, ws.row_offset, ws.col_offset);
  return ws;
}

}  // namespace termes::planner
