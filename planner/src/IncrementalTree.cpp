#include "termes/planner/IncrementalTree.hpp"

#include <algorithm>

#include "termes/planner/RootedTree.hpp"

namespace termes::planner {

IncrementalTree::IncrementalTree(const Grid& grid, const HeightMap& target,
                                 std::vector<int32_t> parent, InnerLoopOptions inner)
    : grid_(grid), target_(&target), inner_(inner) {
  inner_.paper_fallback = false;  // node-by-node choices, as full_cost() recomputes them
  const int32_t n = grid_.cells();
  parent_.resize(static_cast<size_t>(n));
  children_.assign(static_cast<size_t>(n), {kNoChild, kNoChild, kNoChild, kNoChild});
  lists_.resize(static_cast<size_t>(n));
  shift_.assign(static_cast<size_t>(n), 0);
  mark_.assign(static_cast<size_t>(n) + 1, 0);
  dirty_.assign(static_cast<size_t>(n) + 1, 0);
  for (int32_t c = 0; c < n; ++c) {
    parent_[c] = parent[c] == kReservoir ? root() : parent[c];
    if (parent_[c] != root()) {
      auto& ch = children_[parent_[c]];
      *std::find(ch.begin(), ch.end(), kNoChild) = c;  // cells are visited in ascending order
    }
  }
  const RootedTree tree(std::move(parent));
  const auto& order = tree.bfs_order();
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    if (*it != tree.root()) recompute(*it);
  log_.clear();
}

std::vector<int32_t> IncrementalTree::parent_array() const {
  std::vector<int32_t> out(parent_);
  for (int32_t& p : out)
    if (p == root()) p = kReservoir;
  return out;
}

void IncrementalTree::set_parent(int32_t node, int32_t p) {
  const int32_t old = parent_[node];
  if (old != root()) {
    auto& ch = children_[old];
    auto it = std::find(ch.begin(), ch.end(), node);
    std::move(it + 1, ch.end(), it);
    ch.back() = kNoChild;
  }
  parent_[node] = p;
  if (p != root()) {
    auto& ch = children_[p];
    auto end = std::find(ch.begin(), ch.end(), kNoChild);
    *end = node;
    std::sort(ch.begin(), end + 1);  // canonical order, whatever the history
  }
}

bool IncrementalTree::recompute(int32_t node) {
  kids_.clear();
  Saved saved{node, {}, {}};
  saved.child_shift.fill({kNoChild, 0});
  const auto& ch = children_[node];
  for (size_t i = 0; i < ch.size() && ch[i] != kNoChild; ++i) {
    kids_.push_back({lists_[ch[i]], 0});
    saved.child_shift[i] = {ch[i], shift_[ch[i]]};
  }
  const int32_t h = target_->data()[node];
  if (inner_.mode == InnerLoop::PhaseOffsets) {
    best_shifted_list(h, kids_, inner_.max_offset, scratch_);
  } else {
    construct_list(h, kids_, scratch_);
  }
  cost_ += total_variation(scratch_) - total_variation(lists_[node]);
  saved.list = std::move(lists_[node]);
  const bool changed = scratch_ != saved.list;
  log_.push_back(std::move(saved));
  lists_[node] = scratch_;
  for (size_t i = 0; i < kids_.size(); ++i) shift_[ch[i]] = kids_[i].shift;
  if (changed) dirty_[node] = move_;
  return changed;
}

void IncrementalTree::recompute_paths(const std::vector<int32_t>& bottom_up, int32_t start_a,
                                      int32_t start_b) {
  ++move_;
  for (int32_t x : bottom_up) recompute(x);
  // Two paths to S that may merge: recompute the part of b's path below the
  // merge first, then a's, so every node follows its changed children. The
  // start nodes changed children and are always recomputed; above them a
  // node is recomputed only if a child's list changed, and once past the
  // merge an unchanged node ends the walk (nothing above it can change).
  auto child_dirty = [&](int32_t x) {
    for (int32_t c : children_[x])
      if (c != kNoChild && dirty_[c] == move_) return true;
    return false;
  };
  ++stamp_;
  for (int32_t x = start_a; x != root(); x = parent_[x]) mark_[x] = stamp_;
  int32_t merge = root();
  for (int32_t x = start_b; x != root(); x = parent_[x]) {
    if (mark_[x] == stamp_) {
      merge = x;
      break;
    }
    if (x == start_b || child_dirty(x)) recompute(x);
  }
  bool past_merge = merge == root() && start_b == root();
  for (int32_t x = start_a; x != root(); x = parent_[x]) {
    if (x == merge) past_merge = true;
    const bool must = x == start_a || x == start_b || child_dirty(x);
    if (must) recompute(x);
    if (past_merge && !(must && dirty_[x] == move_)) break;
  }
}

bool IncrementalTree::random_move(SplitMix64& rng) {
  const int32_t n = grid_.cells();
  log_.clear();
  reparents_.clear();
  int32_t u = focus_.empty() ? static_cast<int32_t>(rng.below(static_cast<uint64_t>(n)))
                             : focus_[rng.below(focus_.size())];
  int32_t nb[4];
  const int k = grid_.neighbours(u, nb);
  const int choices = k + (grid_.is_boundary(u) ? 1 : 0);
  const int pick = static_cast<int>(rng.below(static_cast<uint64_t>(choices)));
  int32_t v = pick < k ? nb[pick] : root();
  if (parent_[u] == v || (v != root() && parent_[v] == u)) return false;

  // The cycle: u .. lca and v .. lca, each node standing for its parent edge.
  ++stamp_;
  for (int32_t x = u;; x = parent_[x]) {
    mark_[x] = stamp_;
    if (x == root()) break;
  }
  int32_t lca = v;
  while (mark_[lca] != stamp_) lca = parent_[lca];
  std::vector<int32_t> path_u, path_v;
  for (int32_t x = u; x != lca; x = parent_[x]) path_u.push_back(x);
  for (int32_t x = v; x != lca; x = parent_[x]) path_v.push_back(x);
  const size_t edges = path_u.size() + path_v.size();
  size_t idx = static_cast<size_t>(rng.below(edges));
  if (idx >= path_u.size()) {  // the removed edge is on v's side: swap roles
    idx -= path_u.size();
    std::swap(u, v);
    std::swap(path_u, path_v);
  }
  const int32_t a = path_u[idx];
  const int32_t old_parent = parent_[a];
  // Reverse the path u .. a and hang u from v.
  for (size_t i = idx; i >= 1; --i) {
    reparents_.push_back({path_u[i], parent_[path_u[i]]});
    set_parent(path_u[i], path_u[i - 1]);
  }
  reparents_.push_back({u, parent_[u]});
  set_parent(u, v);
  saved_cost_ = cost_;
  std::vector<int32_t> reversed(path_u.begin(),
                                path_u.begin() + static_cast<std::ptrdiff_t>(idx) + 1);
  std::reverse(reversed.begin(), reversed.end());  // a (now deepest) first
  recompute_paths(reversed, v, old_parent);
  return true;
}

void IncrementalTree::undo() {
  for (auto it = log_.rbegin(); it != log_.rend(); ++it) {
    lists_[it->node] = std::move(it->list);
    for (const auto& [child, shift] : it->child_shift)
      if (child != kNoChild) shift_[child] = shift;
  }
  log_.clear();
  for (auto it = reparents_.rbegin(); it != reparents_.rend(); ++it)
    set_parent(it->node, it->old_parent);
  reparents_.clear();
  cost_ = saved_cost_;
}

std::vector<int32_t> IncrementalTree::busy_cells() const {
  std::vector<bool> busy(static_cast<size_t>(grid_.cells()), false);
  int32_t nb[4];
  for (int32_t c = 0; c < grid_.cells(); ++c) {
    if (*std::max_element(lists_[c].begin(), lists_[c].end()) == 0) continue;
    busy[c] = true;
    const int k = grid_.neighbours(c, nb);
    for (int i = 0; i < k; ++i) busy[nb[i]] = true;
  }
  std::vector<int32_t> out;
  for (int32_t c = 0; c < grid_.cells(); ++c)
    if (busy[c]) out.push_back(c);
  return out;
}

int64_t IncrementalTree::full_cost() const {
  const RootedTree tree(parent_array());
  return build_marker_lists(tree, *target_, inner_).total_variation();
}

}  // namespace termes::planner
