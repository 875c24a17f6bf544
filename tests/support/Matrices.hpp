#pragma once
// Small height maps written inline in tests.
#include <algorithm>
#include <initializer_list>

#include "termes/core/HeightMap.hpp"

namespace termes::test {

/// A rows x cols height map from its values in row-major order.
inline HeightMap matrix(int rows, int cols, std::initializer_list<int32_t> values) {
  HeightMap m(rows, cols);
  std::copy(values.begin(), values.end(), m.data());
  return m;
}

/// A height map from nested rows, e.g. matrix({{1, 0}, {0, 2}}).
inline HeightMap matrix(std::initializer_list<std::initializer_list<int32_t>> rows) {
  HeightMap m(static_cast<Eigen::Index>(rows.size()),
              static_cast<Eigen::Index>(rows.begin()->size()));
  Eigen::Index r = 0;
  for (const auto& row : rows) {
    Eigen::Index c = 0;
    for (int32_t v : row) m(r, c++) = v;
    ++r;
  }
  return m;
}

}  // namespace termes::test
