#pragma once
#include <optional>
#include <string>
#include <vector>

#include "termes/core/Plan.hpp"
#include "termes/planner/MarkerLists.hpp"
#include "termes/planner/TreeKind.hpp"
#include "termes/planner/TreeSearch.hpp"
#include "termes/planner/Workspace.hpp"

namespace termes::planner {

/// Options of the single-robot planner. Defaults are defined here once; the
/// command line prints them from this struct.
struct PlannerOptions {
  TreeKind tree = TreeKind::Rmst;
  InnerLoopOptions inner;  ///< phase offsets by default; InnerLoop::Paper reproduces Algorithm 3
  SearchOptions search;    ///< used by TreeKind::Search
  /// Hand back the plan on the smallest workspace that holds it
  /// (trim_workspace): shorter walks, the same actions.
  bool trim = false;
};

/// What make_plan() found besides the plan.
struct PlanReport {
  std::optional<SearchResult> search;  ///< set for TreeKind::Search
};

/// The spanning tree (parent array) a strategy picks for a workspace. Not
/// defined for TreeKind::Tbt, which is not a single tree, nor for Search.
std::vector<int32_t> build_tree(const Workspace& ws, TreeKind kind);

/// The inner loop on a given tree: marker lists, then event-tree traversal.
Plan plan_on_tree(const Workspace& ws, std::vector<int32_t> parent, std::string tree_name,
                  const InnerLoopOptions& inner = {});

/// Plans `input` end to end: workspace, outer-loop tree, inner loop.
Plan make_plan(const HeightMap& input, const PlannerOptions& options = {},
               PlanReport* report = nullptr);

}  // namespace termes::planner
