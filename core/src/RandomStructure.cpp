#include "termes/core/RandomStructure.hpp"

#include <cmath>
#include <numeric>
#include <vector>

namespace termes {

uint64_t SplitMix64::below(uint64_t n) {
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t x;
  do x = next();
  while (x >= limit);
  return x % n;
}

HeightMap random_structure(int32_t rows, int32_t cols, int32_t max_height, double empty_fraction,
                           uint64_t seed) {
  SplitMix64 rng(seed);
  const int64_t cells = int64_t{rows} * cols;
  const auto empty =
      static_cast<int64_t>(std::llround(empty_fraction * static_cast<double>(cells)));
  std::vector<int64_t> order(static_cast<size_t>(cells));
  std::iota(order.begin(), order.end(), 0);
  for (int64_t i = cells - 1; i > 0; --i)
    std::swap(order[i], order[rng.below(static_cast<uint64_t>(i) + 1)]);
  HeightMap m(rows, cols);
  for (int64_t k = 0; k < cells; ++k)
    m.data()[order[k]] =
        k < empty ? 0 : static_cast<int32_t>(1 + rng.below(static_cast<uint64_t>(max_height)));
  return m;
}

}  // namespace termes
