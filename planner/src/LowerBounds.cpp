#include "termes/planner/LowerBounds.hpp"

#include <algorithm>
#include <limits>
#include <vector>

#include "termes/planner/Workspace.hpp"

namespace termes::planner {

namespace {

constexpr int64_t kInf = std::numeric_limits<int64_t>::max() / 4;

// E(t) of LowerBounds.hpp for the tower at workspace cell t.
int64_t tower_excess(const Workspace& ws, int32_t t, std::vector<int64_t>& next,
                     std::vector<int64_t>& cur) {
  const Grid& g = ws.grid;
  const int32_t H = ws.height(t);
  const int32_t r0 = std::max(0, g.row(t) - H), r1 = std::min(g.rows - 1, g.row(t) + H);
  const int32_t c0 = std::max(0, g.col(t) - H), c1 = std::min(g.cols - 1, g.col(t) + H);
  const Grid w{r1 - r0 + 1, c1 - c0 + 1};  // the window, in its own coordinates
  auto cell = [&](int32_t k) { return g.index(r0 + w.row(k), c0 + w.col(k)); };
  const int32_t tw = w.index(g.row(t) - r0, g.col(t) - c0);
  next.assign(static_cast<size_t>(w.cells()), 0);  // d >= H-1: no height is required
  cur.resize(static_cast<size_t>(w.cells()));
  int32_t nb[4];
  // After the pass for d, next[k] is the least excess of a path from an
  // entry to window cell k, k being d steps before n; t itself is avoided.
  const int32_t tr = g.row(t) - r0, tc = g.col(t) - c0;
  for (int32_t d = H - 2; d >= 1; --d) {
    const int32_t need = H - 1 - d;
    // A cell d steps before a neighbour of t is within d + 1 of t; layer d
    // only reads layer d + 1 within d + 2, which the previous pass wrote.
    const int32_t radius = d + 1;
    for (int32_t r = std::max(0, tr - radius); r <= std::min(w.rows - 1, tr + radius); ++r) {
      const int32_t span = radius - std::abs(r - tr);
      for (int32_t c = std::max(0, tc - span); c <= std::min(w.cols - 1, tc + span); ++c) {
        const int32_t k = w.index(r, c);
        if (k == tw) {
          cur[k] = kInf;
          continue;
        }
        const int32_t cell_id = cell(k);
        int64_t best = (g.is_boundary(cell_id) && need <= 1) ? 0 : kInf;
        const int n = w.neighbours(k, nb);
        for (int i = 0; i < n; ++i) best = std::min(best, next[nb[i]]);
        cur[k] = best >= kInf ? kInf : best + std::max(0, need - ws.height(cell_id));
      }
    }
    std::swap(cur, next);
  }
  // next now holds layer d = 1 (or the void layer when H = 2).
  int64_t through_t = kInf;  // paths ... m, t, n: m is one step before t at height H-1
  int n_t = w.neighbours(tw, nb);
  for (int i = 0; i < n_t; ++i) through_t = std::min(through_t, next[nb[i]]);
  int64_t best = kInf;
  int32_t nb2[4];
  for (int i = 0; i < n_t; ++i) {
    const int32_t nk = nb[i], n_cell = cell(nk);
    int64_t before = through_t;
    if (g.is_boundary(n_cell) && H - 1 <= 1) before = 0;
    const int m = w.neighbours(nk, nb2);
    for (int j = 0; j < m; ++j)
      if (nb2[j] != tw) before = std::min(before, next[nb2[j]]);
    if (before < kInf) best = std::min(best, before + std::max(0, H - 1 - ws.height(n_cell)));
  }
  return best >= kInf ? 0 : best;
}

}  // namespace

LowerBounds lower_bounds(const HeightMap& input, int64_t work_budget) {
  LowerBounds b;
  b.sum_of_heights = sum_of_heights(input);
  b.ramp_excess = b.sum_of_heights;
  if (input.size() == 0 || input.maxCoeff() < 2) return b;
  const Workspace ws = compute_workspace(input);
  std::vector<int32_t> towers;
  for (int32_t c = 0; c < ws.cells(); ++c)
    if (ws.height(c) >= 2) towers.push_back(c);
  std::stable_sort(towers.begin(), towers.end(),
                   [&](int32_t a, int32_t c) { return ws.height(a) > ws.height(c); });
  std::vector<int64_t> next, cur;
  int64_t excess = 0, work = 0;
  for (int32_t t : towers) {
    const int64_t h = ws.height(t);
    work += 2 * h * h * h / 3 + 1;  // the diamonds of all layers
    if (work > work_budget && t != towers.front()) break;
    excess = std::max(excess, tower_excess(ws, t, next, cur));
  }
  b.ramp_excess = b.sum_of_heights + 2 * excess;
  return b;
}

}  // namespace termes::planner
