#include "termes/planner/PlanGeneration.hpp"

namespace termes::planner {

namespace {
struct EventNode {
  int32_t node;
  int32_t value;
  int32_t k;  // the phase in the node's own frame (its parent's minus its delay)
};
}  // namespace

void generate_actions(const RootedTree& tree, const MarkerLists& lists, std::vector<Action>& out) {
  const int32_t root = tree.root();
  const int32_t intervals = lists.length(root) - 1;  // M of Algorithm 4
  std::vector<EventNode> stack;
  std::vector<EventNode> kids;  // S can have many children
  for (int32_t phase = 1; phase <= intervals; ++phase) {
    const bool positive = phase % 2 == 1;
    if (!lists.active(root, phase)) continue;
    stack.push_back({root, 0, phase});
    while (!stack.empty()) {
      const auto [node, v, k] = stack.back();
      stack.pop_back();
      const int32_t first = lists.of(node)[k - 1];  // interval k runs from marker k to k+1
      if (node != root) {
        // Algorithm 5 step 2 / Algorithm 6 step 2.
        if (positive && v > first) out.push_back({Op::Add, node});
        if (!positive && v < first) out.push_back({Op::Remove, node});
      }
      // The event-tree children of (node, v): values w of child super-nodes
      // whose supporting node is v. In a positive tree the support of w is the
      // lowest parent value >= w-1, i.e. max(first, w-1); in a negative tree
      // the highest parent value <= w, i.e. min(first, w). A delayed child
      // sits at 0 before its own first interval, doing nothing.
      kids.clear();
      // node and k by init-capture: clang before 16 cannot capture structured bindings.
      auto take = [&, node = node, k = k](int32_t w) {
        for (int32_t c : tree.children(node)) {
          const int32_t kc = k - lists.shift(c);
          // No k-th interval, or nothing in the subtree moves in it: an
          // inactive subtree's traversal would emit no action, so skip it.
          if (kc < 1 || lists.length(c) <= kc || !lists.active(c, kc)) continue;
          const auto lc = lists.of(c);
          const int32_t lo = std::min(lc[kc - 1], lc[kc]), hi = std::max(lc[kc - 1], lc[kc]);
          if (w >= lo && w <= hi) kids.push_back({c, w, kc});
        }
      };
      if (positive) {
        // Lower-valued siblings first (Algorithm 5 step 1).
        if (v == first) {
          take(first);
          take(first + 1);
        } else {
          take(v + 1);
        }
      } else {
        // Higher-valued siblings first (Algorithm 6 step 1).
        if (v == first) {
          take(first + 1);
          take(first);
        } else {
          take(v);
        }
      }
      stack.insert(stack.end(), kids.rbegin(), kids.rend());
    }
  }
}

}  // namespace termes::planner
