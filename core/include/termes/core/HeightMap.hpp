#pragma once
#include <cstdint>

#include <Eigen/Core>

namespace termes {

/// A matrix of tower heights, row-major so that cell (r, c) has the linear
/// index r * cols + c used by every per-cell array in termes.
using HeightMap = Eigen::Matrix<int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Index of the reservoir node S in parent arrays.
inline constexpr int32_t kReservoir = -1;

/// Rectangular grid geometry: linear cell indices, 4-neighbours, boundary.
struct Grid {
  int32_t rows = 0;
  int32_t cols = 0;

  int32_t cells() const { return rows * cols; }
  int32_t index(int32_t r, int32_t c) const { return r * cols + c; }
  int32_t row(int32_t cell) const { return cell / cols; }
  int32_t col(int32_t cell) const { return cell % cols; }
  bool contains(int32_t r, int32_t c) const { return r >= 0 && r < rows && c >= 0 && c < cols; }
  bool is_boundary(int32_t cell) const {
    const int32_t r = row(cell), c = col(cell);
    return r == 0 || c == 0 || r == rows - 1 || c == cols - 1;
  }
  bool adjacent(int32_t a, int32_t b) const {
    const int32_t dr = row(a) - row(b), dc = col(a) - col(b);
    return (dr == 0 && (dc == 1 || dc == -1)) || (dc == 0 && (dr == 1 || dr == -1));
  }
  /// Writes the 4-neighbours of `cell` (up, left, right, down order) into
  /// `out` and returns how many there are.
  int neighbours(int32_t cell, int32_t out[4]) const {
    const int32_t r = row(cell), c = col(cell);
    int n = 0;
    if (r > 0) out[n++] = cell - cols;
    if (c > 0) out[n++] = cell - 1;
    if (c + 1 < cols) out[n++] = cell + 1;
    if (r + 1 < rows) out[n++] = cell + cols;
    return n;
  }
};

inline Grid grid_of(const HeightMap& m) {
  return Grid{static_cast<int32_t>(m.rows()), static_cast<int32_t>(m.cols())};
}

/// Sum of all heights: the trivial lower bound on operations.
inline int64_t sum_of_heights(const HeightMap& m) { return m.cast<int64_t>().sum(); }

}  // namespace termes
