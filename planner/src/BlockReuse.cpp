#include "termes/planner/BlockReuse.hpp"

#include <algorithm>
#include <stdexcept>

namespace termes::planner {

namespace {

int32_t standing_cell(const Plan& plan, const Action& a) {
  if (a.has_route()) return a.route_length == 0 ? kReservoir : plan.route(a).back();
  return plan.parent[a.cell];
}

// Number of cells on the tree path from S to `cell` (0 for S itself).
int64_t tree_depth(const Plan& plan, int32_t cell, std::vector<int32_t>& memo) {
  if (cell == kReservoir) return 0;
  if (memo[cell] >= 0) return memo[cell];
  std::vector<int32_t> chain;
  int32_t x = cell;
  while (x != kReservoir && memo[x] < 0) {
    chain.push_back(x);
    x = plan.parent[x];
  }
  int32_t depth = x == kReservoir ? 0 : memo[x];
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) memo[*it] = ++depth;
  return memo[cell];
}

// Cells walked in to stand for `a`: its explicit route, or the tree path.
int64_t route_length(const Plan& plan, const Action& a, std::vector<int32_t>& memo) {
  return a.has_route() ? int64_t{a.route_length} : tree_depth(plan, plan.parent[a.cell], memo);
}

// Shortest legal walk from `from` to `to` on heights h, at most `limit`
// cells long; empty if there is none.
std::vector<int32_t> shortest_walk(const Grid& g, const int32_t* h, int32_t from, int32_t to,
                                   int64_t limit, std::vector<int32_t>& prev) {
  std::vector<int32_t> frontier{from}, next, touched{from};
  prev[from] = from;
  bool found = from == to;
  for (int64_t len = 1; !found && len < limit && !frontier.empty(); ++len) {
    next.clear();
    int32_t nb[4];
    for (int32_t v : frontier) {
      const int k = g.neighbours(v, nb);
      for (int i = 0; i < k && !found; ++i) {
        const int32_t w = nb[i];
        if (prev[w] != -1 || std::abs(h[v] - h[w]) > 1) continue;
        prev[w] = v;
        touched.push_back(w);
        next.push_back(w);
        found = w == to;
      }
    }
    frontier.swap(next);
  }
  std::vector<int32_t> path;
  if (found)
    for (int32_t x = to;; x = prev[x]) {
      path.push_back(x);
      if (x == from) break;
    }
  std::reverse(path.begin(), path.end());
  for (int32_t t : touched) prev[t] = -1;
  return path;
}

}  // namespace

std::vector<int32_t> action_route(const Plan& plan, const Action& a) {
  if (a.has_route()) {
    const auto r = plan.route(a);
    return {r.begin(), r.end()};
  }
  std::vector<int32_t> path;
  for (int32_t x = plan.parent[a.cell]; x != kReservoir; x = plan.parent[x]) path.push_back(x);
  std::reverse(path.begin(), path.end());
  return path;
}

TravelStats travel_stats(const Plan& plan) {
  TravelStats s;
  std::vector<int32_t> memo(plan.parent.size(), -1);
  int64_t out_blocks = 0;
  for (size_t i = 0; i < plan.actions.size(); ++i) {
    const Action& a = plan.actions[i];
    const bool next_carries = i + 1 < plan.actions.size() && plan.actions[i + 1].carry;
    if (a.carry) {
      s.distance += a.route_length - 1;  // from the previous standing cell
    } else {
      ++s.trips;
      s.distance +=
          route_length(plan, a, memo);  // in: entering plus the moves to the standing cell
    }
    // Out again: back along the route in, or, for a carried block, along the
    // tree path from the standing cell (the way its own route came in).
    if (!next_carries)
      s.distance +=
          a.carry ? tree_depth(plan, standing_cell(plan, a), memo) : route_length(plan, a, memo);
    out_blocks += a.op == Op::Add ? 1 : -1;
    if (out_blocks > s.peak_blocks) {
      s.peak_blocks = out_blocks;
      s.peak_after = static_cast<int64_t>(i);
    }
  }
  return s;
}

int64_t cancel_inverse_pairs(Plan& plan) {
  std::vector<Action> kept;
  kept.reserve(plan.actions.size());
  for (const Action& a : plan.actions) {
    if (a.carry) throw std::logic_error("cancel_inverse_pairs: the plan has carried actions");
    if (!kept.empty() && kept.back().cell == a.cell && kept.back().op != a.op) {
      kept.pop_back();
      continue;
    }
    kept.push_back(a);
  }
  const auto removed = static_cast<int64_t>(plan.actions.size() - kept.size());
  plan.actions = std::move(kept);
  return removed;
}

int64_t short_circuit(Plan& plan) {
  const Grid& g = plan.workspace;
  HeightMap heights = plan.start();
  int32_t* h = heights.data();
  std::vector<int32_t> prev(static_cast<size_t>(g.cells()), -1);
  std::vector<int32_t> memo(plan.parent.size(), -1);
  int64_t chains = 0;
  for (size_t i = 0; i < plan.actions.size(); ++i) {
    const Action a = plan.actions[i];
    h[a.cell] += a.op == Op::Add ? 1 : -1;
    if (a.op != Op::Remove || i + 1 >= plan.actions.size()) continue;
    Action& b = plan.actions[i + 1];
    if (b.op != Op::Add || b.carry) continue;
    const int32_t from = standing_cell(plan, a), to = standing_cell(plan, b);
    if (from == kReservoir || to == kReservoir) continue;
    // Going back out and in again costs route_length(plan, a, memo) + route_length(plan, b, memo)
    // steps.
    const int64_t round_trip = route_length(plan, a, memo) + route_length(plan, b, memo);
    const std::vector<int32_t> walk = shortest_walk(g, h, from, to, round_trip, prev);
    if (walk.empty() || static_cast<int64_t>(walk.size()) - 1 >= round_trip) continue;
    b.route_offset = static_cast<int32_t>(plan.route_cells.size());
    b.route_length = static_cast<int32_t>(walk.size());
    plan.route_cells.insert(plan.route_cells.end(), walk.begin(), walk.end());
    b.carry = true;
    ++chains;
  }
  return chains;
}

}  // namespace termes::planner
