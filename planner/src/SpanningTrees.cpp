#include "termes/planner/SpanningTrees.hpp"

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <stdexcept>

#include <boost/multiprecision/cpp_int.hpp>

namespace termes::planner {

namespace {

__extension__ typedef __int128 Int128;
using BigInt = boost::multiprecision::cpp_int;

class DisjointSets {
 public:
  explicit DisjointSets(int32_t n) : up_(static_cast<size_t>(n)) {
    std::iota(up_.begin(), up_.end(), 0);
  }
  int32_t find(int32_t x) {
    while (up_[x] != x) x = up_[x] = up_[up_[x]];
    return x;
  }
  bool unite(int32_t a, int32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    up_[a] = b;
    return true;
  }

 private:
  std::vector<int32_t> up_;
};

// Kruskal over edges already in the order they should be tried. S is node n.
std::vector<int32_t> kruskal(const Grid& grid, const std::vector<GraphEdge>& edges,
                             const std::vector<int32_t>& order) {
  const int32_t n = grid.cells();
  DisjointSets sets(n + 1);
  std::vector<GraphEdge> chosen;
  chosen.reserve(static_cast<size_t>(n));
  for (int32_t i : order) {
    const GraphEdge& e = edges[i];
    if (sets.unite(e.a, e.b == kReservoir ? n : e.b)) {
      chosen.push_back(e);
      if (static_cast<int32_t>(chosen.size()) == n) break;
    }
  }
  return orient_from_reservoir(grid, chosen);
}

int32_t abs_diff(int32_t a, int32_t b) { return a > b ? a - b : b - a; }

// Scaled usefulness U(cell) = D * u(cell), exact in Int.
template <class Int>
std::vector<Int> scaled_usefulness(const Workspace& ws, const Int& D) {
  const Grid& g = ws.grid;
  std::vector<Int> U(static_cast<size_t>(g.cells()), Int(0));
  for (int32_t cell = 0; cell < g.cells(); ++cell) {
    const int32_t h = ws.height(cell);
    if (h == 0) continue;
    const Int q = D / Int(h);
    const int32_t r0 = g.row(cell), c0 = g.col(cell);
    for (int32_t dr = -(h - 1); dr <= h - 1; ++dr) {
      const int32_t r = r0 + dr;
      if (r < 0 || r >= g.rows) continue;
      const int32_t rem = h - 1 - std::abs(dr);
      for (int32_t dc = -rem; dc <= rem; ++dc) {
        const int32_t c = c0 + dc;
        if (c < 0 || c >= g.cols) continue;
        U[static_cast<size_t>(g.index(r, c))] += q * Int(h - std::abs(dr) - std::abs(dc));
      }
    }
  }
  return U;
}

template <class Int>
std::vector<int32_t> reweighted_mst_with(const Workspace& ws, const Int& D) {
  const Grid& g = ws.grid;
  const std::vector<Int> U = scaled_usefulness(ws, D);
  const std::vector<GraphEdge> edges = graph_edges(g);
  // weight = (1 + |dh|) / (1 + u_a + u_b) = num / den with num = (1+|dh|) D
  // and den = D + U_a + U_b; S edges are exactly 0 and come first.
  std::vector<Int> num(edges.size()), den(edges.size());
  std::vector<int32_t> order;
  std::vector<int32_t> grid_order;
  for (int32_t i = 0; i < static_cast<int32_t>(edges.size()); ++i) {
    const GraphEdge& e = edges[i];
    if (e.b == kReservoir) {
      order.push_back(i);
      continue;
    }
    num[i] = Int(1 + abs_diff(ws.height(e.a), ws.height(e.b))) * D;
    den[i] = D + U[e.a] + U[e.b];
    grid_order.push_back(i);
  }
  std::stable_sort(grid_order.begin(), grid_order.end(),
                   [&](int32_t x, int32_t y) { return num[x] * den[y] < num[y] * den[x]; });
  order.insert(order.end(), grid_order.begin(), grid_order.end());
  return kruskal(g, edges, order);
}

BigInt height_lcm(const Workspace& ws) {
  std::vector<bool> seen(static_cast<size_t>(ws.target.maxCoeff()) + 1, false);
  BigInt D = 1;
  for (int32_t cell = 0; cell < ws.cells(); ++cell) {
    const int32_t h = ws.height(cell);
    if (h > 0 && !seen[h]) {
      seen[h] = true;
      D = boost::multiprecision::lcm(D, BigInt(h));
    }
  }
  return D;
}

// True if every product num * den in reweighted_mst_with fits in Int128.
// U <= D * (number of cells within manhattan distance H-1) <= D * 2H^2.
bool fits_int128(const Workspace& ws, const BigInt& D) {
  const BigInt H = ws.target.maxCoeff();
  const BigInt bound = (H + 1) * D * (D + 4 * H * H * D);
  return bound < (BigInt(1) << 126);
}

}  // namespace

std::vector<GraphEdge> graph_edges(const Grid& g) {
  std::vector<GraphEdge> edges;
  edges.reserve(static_cast<size_t>(g.cells()) * 2 + static_cast<size_t>(2 * (g.rows + g.cols)));
  for (int32_t cell = 0; cell < g.cells(); ++cell)
    if (g.is_boundary(cell)) edges.push_back({cell, kReservoir});
  for (int32_t r = 0; r < g.rows; ++r) {
    for (int32_t c = 0; c < g.cols; ++c) {
      const int32_t cell = g.index(r, c);
      if (c + 1 < g.cols) edges.push_back({cell, cell + 1});
      if (r + 1 < g.rows) edges.push_back({cell, cell + g.cols});
    }
  }
  return edges;
}

std::vector<int32_t> row_by_row_tree(const Grid& g, bool last) {
  std::vector<int32_t> parent(static_cast<size_t>(g.cells()));
  for (int32_t r = 0; r < g.rows; ++r) {
    for (int32_t c = 0; c < g.cols; ++c) {
      const int32_t cell = g.index(r, c);
      if (!last)
        parent[cell] = c == 0 ? kReservoir : cell - 1;
      else
        parent[cell] = c == g.cols - 1 ? kReservoir : cell + 1;
    }
  }
  return parent;
}

std::vector<int32_t> column_by_column_tree(const Grid& g, bool last) {
  std::vector<int32_t> parent(static_cast<size_t>(g.cells()));
  for (int32_t r = 0; r < g.rows; ++r) {
    for (int32_t c = 0; c < g.cols; ++c) {
      const int32_t cell = g.index(r, c);
      if (!last)
        parent[cell] = r == 0 ? kReservoir : cell - g.cols;
      else
        parent[cell] = r == g.rows - 1 ? kReservoir : cell + g.cols;
    }
  }
  return parent;
}

std::vector<int32_t> minimum_spanning_tree(const Workspace& ws) {
  const std::vector<GraphEdge> edges = graph_edges(ws.grid);
  // Counting sort by integer weight: stable, so ties keep canonical order.
  const int32_t max_w = ws.target.maxCoeff();
  std::vector<std::vector<int32_t>> buckets(static_cast<size_t>(max_w) + 1);
  for (int32_t i = 0; i < static_cast<int32_t>(edges.size()); ++i) {
    const GraphEdge& e = edges[i];
    const int32_t w = e.b == kReservoir ? 0 : abs_diff(ws.height(e.a), ws.height(e.b));
    buckets[w].push_back(i);
  }
  std::vector<int32_t> order;
  order.reserve(edges.size());
  for (const auto& b : buckets) order.insert(order.end(), b.begin(), b.end());
  return kruskal(ws.grid, edges, order);
}

std::vector<int32_t> reweighted_mst(const Workspace& ws) {
  const BigInt D = height_lcm(ws);
  if (fits_int128(ws, D)) return reweighted_mst_with<Int128>(ws, static_cast<Int128>(D));
  return reweighted_mst_with<BigInt>(ws, D);
}

std::vector<long double> usefulness_factors(const Workspace& ws) {
  const BigInt D = height_lcm(ws);
  const std::vector<BigInt> U = scaled_usefulness(ws, D);
  std::vector<long double> out;
  out.reserve(U.size());
  for (const BigInt& u : U)
    out.push_back(static_cast<long double>(u) / static_cast<long double>(D));
  return out;
}

std::vector<int32_t> orient_from_reservoir(const Grid& g, const std::vector<GraphEdge>& edges) {
  const int32_t n = g.cells();
  if (static_cast<int32_t>(edges.size()) != n)
    throw std::invalid_argument("tree edges: expected one per cell");
  // Adjacency in CSR form; S is node n.
  std::vector<int32_t> begin(static_cast<size_t>(n) + 2, 0), adj(edges.size() * 2);
  for (const GraphEdge& e : edges) {
    ++begin[e.a + 1];
    ++begin[(e.b == kReservoir ? n : e.b) + 1];
  }
  for (int32_t v = 0; v <= n; ++v) begin[v + 1] += begin[v];
  std::vector<int32_t> fill(begin.begin(), begin.end() - 1);
  for (const GraphEdge& e : edges) {
    const int32_t b = e.b == kReservoir ? n : e.b;
    adj[fill[e.a]++] = b;
    adj[fill[b]++] = e.a;
  }
  std::vector<int32_t> parent(static_cast<size_t>(n), -2);
  std::vector<int32_t> queue{n};
  queue.reserve(static_cast<size_t>(n) + 1);
  for (size_t i = 0; i < queue.size(); ++i) {
    const int32_t v = queue[i];
    for (int32_t k = begin[v]; k < begin[v + 1]; ++k) {
      const int32_t w = adj[k];
      if (w == n || parent[w] != -2) continue;
      parent[w] = v == n ? kReservoir : v;
      queue.push_back(w);
    }
  }
  if (static_cast<int32_t>(queue.size()) != n + 1)
    throw std::invalid_argument("tree edges do not span the grid");
  return parent;
}

}  // namespace termes::planner
