#include "termes/sim/PlanChecker.hpp"

#include <algorithm>
#include <vector>

#include <fmt/format.h>

#include "termes/sim/WorldRules.hpp"

namespace termes::sim {

std::string_view rule_name(PlanRule rule) {
  switch (rule) {
    case PlanRule::Malformed: return "malformed";
    case PlanRule::ParentNotAdjacent: return "parent-not-adjacent";
    case PlanRule::ReservoirNotBoundary: return "reservoir-parent-not-boundary";
    case PlanRule::ParentCycle: return "parent-cycle";
    case PlanRule::RouteStartNotBoundary: return "route-start-not-boundary";
    case PlanRule::RouteEntryTooHigh: return "route-entry-too-high";
    case PlanRule::RouteStepNotAdjacent: return "route-step-not-adjacent";
    case PlanRule::RouteStepTooSteep: return "route-step-too-steep";
    case PlanRule::StandNotAdjacent: return "stand-not-adjacent";
    case PlanRule::AddHeightMismatch: return "add-height-mismatch";
    case PlanRule::RemoveHeightMismatch: return "remove-height-mismatch";
    case PlanRule::RemoveFromGround: return "remove-from-ground";
    case PlanRule::Unreachable: return "unreachable";
    case PlanRule::CarryWithoutBlock: return "carry-without-block";
    case PlanRule::CarryRouteStart: return "carry-route-start";
    case PlanRule::Stranded: return "stranded";
    case PlanRule::FinalHeightMismatch: return "final-height-mismatch";
  }
  return "?";
}

std::string PlanCheckResult::message() const {
  if (!violation) return "ok";
  const PlanViolation& v = *violation;
  if (v.action < 0) return fmt::format("parent array: {}: {}", rule_name(v.rule), v.detail);
  return fmt::format("action {}: {}: {}", v.action, rule_name(v.rule), v.detail);
}

namespace {

constexpr int32_t kOutside = kReservoir;

// Fenwick tree over an Euler tour: range add, point query. A bad parent edge
// of cell v adds 1 over v's subtree, so the point value at s counts the bad
// edges on s's implicit route.
class RangeCounter {
 public:
  explicit RangeCounter(int32_t n) : t_(static_cast<size_t>(n) + 1, 0) {}
  void add(int32_t begin, int32_t end, int32_t delta) {
    point_add(begin, delta);
    point_add(end, -delta);
  }
  int32_t at(int32_t i) const {
    int32_t s = 0;
    for (++i; i > 0; i -= i & -i) s += t_[i];
    return s;
  }

 private:
  void point_add(int32_t i, int32_t d) {
    for (++i; i < static_cast<int32_t>(t_.size()); i += i & -i) t_[i] += d;
  }
  std::vector<int32_t> t_;
};

class Replay {
 public:
  Replay(const Plan& plan, const PlanCheckOptions& options)
      : plan_(plan),
        g_(plan.workspace),
        heights_(plan.start()),
        h_(heights_.data()),
        counter_(g_.cells()) {
    const auto budget = static_cast<double>(g_.cells()) * static_cast<double>(plan.actions.size());
    using R = PlanCheckOptions::Reachability;
    bfs_ = options.reachability == R::Always ||
           (options.reachability == R::Auto && budget <= static_cast<double>(options.auto_budget));
  }

  PlanCheckResult run() {
    PlanCheckResult result;
    result.reachability_checked = bfs_;
    if (auto v = check_shape()) {
      result.violation = std::move(v);
      return result;
    }
    if (auto v = check_parents()) {
      result.violation = std::move(v);
      return result;
    }
    build_route_index();
    for (size_t i = 0; i < plan_.actions.size(); ++i) {
      next_carries_ = i + 1 < plan_.actions.size() && plan_.actions[i + 1].carry;
      if (auto v = apply(plan_.actions[i])) {
        v->action = static_cast<int64_t>(i);
        result.violation = std::move(v);
        return result;
      }
    }
    const HeightMap target = plan_.target();
    for (int32_t cell = 0; cell < g_.cells(); ++cell) {
      if (h_[cell] != target.data()[cell]) {
        result.violation =
            PlanViolation{static_cast<int64_t>(plan_.actions.size()), PlanRule::FinalHeightMismatch,
                          fmt::format("{} ends at height {}, the structure needs {}", where(cell),
                                      h_[cell], target.data()[cell])};
        return result;
      }
    }
    return result;
  }

 private:
  std::string where(int32_t cell) const {
    return fmt::format("({}, {})", g_.row(cell), g_.col(cell));
  }

  std::optional<PlanViolation> fail(PlanRule rule, std::string detail) const {
    return PlanViolation{-1, rule, std::move(detail)};
  }

  // Plans built in code skip parse_plan's validation; never index out of range.
  std::optional<PlanViolation> check_shape() const {
    const int32_t n = g_.cells();
    if (g_.rows <= 0 || g_.cols <= 0) return fail(PlanRule::Malformed, "empty workspace");
    if (static_cast<int64_t>(plan_.parent.size()) != n)
      return fail(PlanRule::Malformed,
                  fmt::format("{} parent entries for {} cells", plan_.parent.size(), n));
    if (heights_.rows() != g_.rows || heights_.cols() != g_.cols)
      return fail(PlanRule::Malformed, "the initial heights do not match the workspace");
    if (plan_.row_offset < 0 || plan_.col_offset < 0 ||
        plan_.row_offset + plan_.input.rows() > g_.rows ||
        plan_.col_offset + plan_.input.cols() > g_.cols)
      return fail(PlanRule::Malformed, "the input does not fit the workspace at its offsets");
    for (size_t i = 0; i < plan_.actions.size(); ++i) {
      const Action& a = plan_.actions[i];
      auto bad = [&](const std::string& what) {
        return PlanViolation{static_cast<int64_t>(i), PlanRule::Malformed, what};
      };
      if (a.cell < 0 || a.cell >= n) return bad("target cell outside the workspace");
      if (!a.has_route()) continue;
      if (a.route_length < 0 ||
          static_cast<size_t>(a.route_offset) + static_cast<size_t>(a.route_length) >
              plan_.route_cells.size())
        return bad("route outside the route pool");
      for (int32_t c : plan_.route(a))
        if (c < 0 || c >= n) return bad("route cell outside the workspace");
    }
    return std::nullopt;
  }

  std::optional<PlanViolation> check_parents() {
    const auto& parent = plan_.parent;
    for (int32_t cell = 0; cell < g_.cells(); ++cell) {
      const int32_t p = parent[cell];
      if (p == kOutside) {
        if (!g_.is_boundary(cell))
          return fail(PlanRule::ReservoirNotBoundary, fmt::format("{} hangs off S", where(cell)));
      } else if (p < 0 || p >= g_.cells() || !g_.adjacent(cell, p)) {
        return fail(PlanRule::ParentNotAdjacent,
                    fmt::format("parent of {} is not a neighbour", where(cell)));
      }
    }
    // Children in CSR form, then an Euler tour from S; cells it misses are on cycles.
    const int32_t n = g_.cells();
    child_begin_.assign(static_cast<size_t>(n) + 2, 0);
    for (int32_t c = 0; c < n; ++c) ++child_begin_[(parent[c] == kOutside ? n : parent[c]) + 1];
    for (int32_t v = 0; v <= n; ++v) child_begin_[v + 1] += child_begin_[v];
    child_.resize(static_cast<size_t>(n));
    std::vector<int32_t> fill(child_begin_.begin(), child_begin_.end() - 1);
    for (int32_t c = 0; c < n; ++c) child_[fill[parent[c] == kOutside ? n : parent[c]]++] = c;
    tin_.assign(static_cast<size_t>(n), -1);
    tout_.assign(static_cast<size_t>(n), -1);
    int32_t clock = 0;
    std::vector<std::pair<int32_t, int32_t>> stack{{n, child_begin_[n]}};
    while (!stack.empty()) {
      auto& [v, next] = stack.back();
      if (next < child_begin_[v + 1]) {
        const int32_t c = child_[next++];
        tin_[c] = clock++;
        stack.emplace_back(c, child_begin_[c]);
      } else {
        if (v != n) tout_[v] = clock;
        stack.pop_back();
      }
    }
    for (int32_t c = 0; c < n; ++c)
      if (tin_[c] < 0)
        return fail(PlanRule::ParentCycle, fmt::format("{} never reaches S", where(c)));
    return std::nullopt;
  }

  bool edge_bad(int32_t cell) const {
    const int32_t p = plan_.parent[cell];
    return p == kOutside ? !WorldRules::can_enter(h_[cell])
                         : !WorldRules::can_step(h_[cell], h_[p]);
  }

  void build_route_index() {
    bad_.assign(static_cast<size_t>(g_.cells()), false);
    for (int32_t c = 0; c < g_.cells(); ++c) refresh_edge(c);
  }

  void refresh_edge(int32_t cell) {
    const bool bad = edge_bad(cell);
    if (bad == bad_[cell]) return;
    bad_[cell] = bad;
    counter_.add(tin_[cell], tout_[cell], bad ? 1 : -1);
  }

  // Checks the walk S -> ... -> stand; returns the standing height.
  std::optional<PlanViolation> walk_tree_route(int32_t stand) const {
    if (stand == kOutside || counter_.at(tin_[stand]) == 0) return std::nullopt;
    // Some edge on the path is bad: find the first one from S for the report.
    std::vector<int32_t> path;
    for (int32_t v = stand; v != kOutside; v = plan_.parent[v]) path.push_back(v);
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      const int32_t v = *it, p = plan_.parent[v];
      if (p == kOutside && !WorldRules::can_enter(h_[v]))
        return fail(PlanRule::RouteEntryTooHigh,
                    fmt::format("tree route enters at {} of height {}", where(v), h_[v]));
      if (p != kOutside && !WorldRules::can_step(h_[p], h_[v]))
        return fail(PlanRule::RouteStepTooSteep,
                    fmt::format("tree route steps from {} (height {}) to {} (height {})", where(p),
                                h_[p], where(v), h_[v]));
    }
    return std::nullopt;  // unreachable: the counter said a bad edge exists
  }

  std::optional<PlanViolation> walk_explicit_route(std::span<const int32_t> route,
                                                   bool carry) const {
    if (route.empty()) return std::nullopt;
    if (carry) {
      // The robot is already on the grid, at the previous standing cell.
      if (route[0] != last_stand_)
        return fail(PlanRule::CarryRouteStart,
                    fmt::format("carry route starts at {}, the robot stands at {}", where(route[0]),
                                where(last_stand_)));
    } else if (!g_.is_boundary(route[0]))
      return fail(PlanRule::RouteStartNotBoundary,
                  fmt::format("route starts at {}", where(route[0])));
    if (!carry && !WorldRules::can_enter(h_[route[0]]))
      return fail(PlanRule::RouteEntryTooHigh,
                  fmt::format("route enters at {} of height {}", where(route[0]), h_[route[0]]));
    for (size_t k = 1; k < route.size(); ++k) {
      const int32_t a = route[k - 1], b = route[k];
      if (!g_.adjacent(a, b))
        return fail(PlanRule::RouteStepNotAdjacent,
                    fmt::format("route step {} -> {}", where(a), where(b)));
      if (!WorldRules::can_step(h_[a], h_[b]))
        return fail(PlanRule::RouteStepTooSteep,
                    fmt::format("route steps from {} (height {}) to {} (height {})", where(a),
                                h_[a], where(b), h_[b]));
    }
    return std::nullopt;
  }

  std::optional<PlanViolation> apply(const Action& a) {
    const int32_t x = a.cell;
    const char* op = a.op == Op::Add ? "+" : "-";
    if (a.op == Op::Remove && h_[x] == 0)
      return fail(PlanRule::RemoveFromGround, fmt::format("- at {}, which has no block", where(x)));
    if (a.carry && (a.op != Op::Add || last_op_ != Op::Remove || last_stand_ == kOutside ||
                    !a.has_route() || a.route_length == 0))
      return fail(PlanRule::CarryWithoutBlock,
                  "a carry must be an add with a route, right after a removal made on the grid");
    int32_t stand;
    if (a.has_route()) {
      const auto route = plan_.route(a);
      if (auto v = walk_explicit_route(route, a.carry)) return v;
      stand = route.empty() ? kOutside : route.back();
    } else {
      stand = plan_.parent[x];
      if (auto v = walk_tree_route(stand)) return v;
    }
    if (stand == kOutside ? !g_.is_boundary(x) : !g_.adjacent(stand, x))
      return fail(PlanRule::StandNotAdjacent,
                  fmt::format("{} at {} from {}", op, where(x),
                              stand == kOutside ? "outside" : where(stand)));
    const int32_t hs = stand == kOutside ? 0 : h_[stand];
    if (a.op == Op::Add && !WorldRules::can_add(hs, h_[x]))
      return fail(PlanRule::AddHeightMismatch,
                  fmt::format("+ at {} (height {}) from height {}", where(x), h_[x], hs));
    if (a.op == Op::Remove && !WorldRules::can_remove(hs, h_[x]))
      return fail(PlanRule::RemoveHeightMismatch,
                  fmt::format("- at {} (height {}) from height {}", where(x), h_[x], hs));
    if (bfs_ && stand != kOutside && !reachable_cells(g_, h_)[stand])
      return fail(PlanRule::Unreachable, fmt::format("no path from outside to {}", where(stand)));
    h_[x] += a.op == Op::Add ? 1 : -1;
    // A route never needs to cross its own target; if one does, the changed
    // cell may cut the robot off: it must still be able to walk out, unless
    // it carries the block on to the next action.
    if (a.has_route() && stand != kOutside && !next_carries_) {
      const auto route = plan_.route(a);
      // Steps are symmetric, so it can get out iff it is reachable from outside.
      if (std::find(route.begin(), route.end(), x) != route.end() &&
          !reachable_cells(g_, h_)[stand])
        return fail(PlanRule::Stranded, fmt::format("after {} at {} the robot on {} cannot get out",
                                                    op, where(x), where(stand)));
    }
    last_op_ = a.op;
    last_stand_ = stand;
    refresh_edge(x);
    for (int32_t k = child_begin_[x]; k < child_begin_[x + 1]; ++k) refresh_edge(child_[k]);
    return std::nullopt;
  }

  const Plan& plan_;
  Grid g_;
  HeightMap heights_;
  int32_t* h_;
  bool bfs_ = false;
  Op last_op_ = Op::Add;  // no block in hand before the first action
  int32_t last_stand_ = kOutside;
  bool next_carries_ = false;
  std::vector<int32_t> child_begin_, child_, tin_, tout_;
  std::vector<bool> bad_;
  RangeCounter counter_;
};

}  // namespace

PlanCheckResult check_plan(const Plan& plan, const PlanCheckOptions& options) {
  return Replay(plan, options).run();
}

}  // namespace termes::sim
