#pragma once
#include <cstdint>

#include "termes/core/HeightMap.hpp"

namespace termes {

/// SplitMix64: a tiny, fast generator whose output is the same on every
/// platform and standard library, so seeded instances are reproducible.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, n), by rejection so there is no modulo bias.
  uint64_t below(uint64_t n);

 private:
  uint64_t state_;
};

/// A rows x cols structure with exactly round(empty_fraction * cells) empty
/// cells, the others uniform in 1..max_height (the paper's Table 1 recipe).
HeightMap random_structure(int32_t rows, int32_t cols, int32_t max_height, double empty_fraction,
                           uint64_t seed);

}  // namespace termes
