#include "termes/sim/WorldRules.hpp"

namespace termes::sim {

std::vector<bool> reachable_cells(const Grid& g, const int32_t* h) {
  std::vector<bool> seen(static_cast<size_t>(g.cells()), false);
  std::vector<int32_t> queue;
  for (int32_t cell = 0; cell < g.cells(); ++cell) {
    if (g.is_boundary(cell) && WorldRules::can_enter(h[cell])) {
      seen[cell] = true;
      queue.push_back(cell);
    }
  }
  int32_t nb[4];
  for (size_t i = 0; i < queue.size(); ++i) {
    const int32_t v = queue[i];
    const int n = g.neighbours(v, nb);
    for (int k = 0; k < n; ++k) {
      const int32_t w = nb[k];
      if (!seen[w] && WorldRules::can_step(h[v], h[w])) {
        seen[w] = true;
        queue.push_back(w);
      }
    }
  }
  return seen;
}

}  // namespace termes::sim
