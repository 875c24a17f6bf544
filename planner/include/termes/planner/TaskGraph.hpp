#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "termes/core/Plan.hpp"

namespace termes::planner {

/// One block action of a plan, seen as a robot trip from the reservoir and
/// back: enter, walk the route, act, walk back, exit.
struct Trip {
  int64_t action = 0;  ///< index into Plan::actions
  Op op = Op::Add;
  int32_t cell = 0;
  int32_t stand = kReservoir;  ///< the plan's standing cell; kReservoir = act from outside
  int32_t height = 0;          ///< height of `cell` just before the action
  int32_t plan_ticks = 0;      ///< ticks of the trip along the plan's route: 2 x route + 1
  int32_t min_ticks = 0;       ///< ticks no schedule can beat for this action (see TaskGraph)
  /// Ticks from leaving the reservoir to the action, and from the action to
  /// being back, on the shortest conceivable walk. Both 0 for an action made
  /// from outside.
  int32_t min_in = 0;
  int32_t min_out = 0;
};

/// A run of consecutive trips of one operation kind inside one subtree: the
/// unit the coordinator hands to a robot. Its trips run in order.
struct Task {
  int64_t first_trip = 0;
  int32_t trip_count = 0;
  Op op = Op::Add;
  int64_t work_ticks = 0;  ///< sum of plan_ticks of its trips
  int64_t priority = 0;    ///< work_ticks on the longest path from this task to the end
};

/// How coarse the tasks are.
struct TaskGraphOptions {
  /// Most trips in one task. 1 gives the most parallel work; more makes
  /// allocation cheaper. bench robots measures the trade-off.
  int32_t max_trips_per_task = 1;
};

/// The plan as a DAG of tasks (issue 4, part 1). Trip j reads the cells of
/// its route and writes its target cell. Edges are the read-after-write,
/// write-after-read and write-after-write hazards between trips in plan
/// order, lifted to tasks. Hence, if every task starts only after all its
/// predecessors have finished, the cells trip j reads or writes hold
/// exactly the heights they held at step j of the sequential plan from its
/// start until it is done, since every earlier writer of them is an
/// ancestor and every later one a descendant: its route, standing cell and
/// action stay legal. For the tree
/// planner this is the paper's structure: a node's block needs its support
/// in the parent super-node, the parent's next value waits for the subtrees
/// that rest on the current one, and different branches are independent.
struct TaskGraph {
  std::vector<Trip> trips;
  std::vector<Task> tasks;               ///< in plan order, which is a topological order
  std::vector<int64_t> successor_begin;  ///< CSR: successors of task i are
  std::vector<int32_t> successors;       ///<   successors[begin[i] .. begin[i+1])
  std::vector<int32_t> predecessor_count;
  int64_t edges = 0;

  int64_t total_plan_ticks = 0;  ///< one robot walking every trip of the plan in turn
  int64_t total_min_ticks = 0;   ///< sum of Trip::min_ticks
  int64_t critical_path_ticks =
      0;  ///< heaviest path, in plan ticks, with each task finished before its successors start
  /// The longest chain of actions on one cell: its actions take distinct
  /// ticks in order, after the first robot's shortest walk in and before the
  /// last one's shortest walk out.
  int64_t cell_chain_ticks = 0;

  std::span<const int32_t> successors_of(int32_t task) const {
    return {successors.data() + successor_begin[task],
            static_cast<size_t>(successor_begin[task + 1] - successor_begin[task])};
  }
  /// A lower bound on the makespan of any K-robot schedule that performs
  /// these actions, each on a trip of its own from the reservoir and back
  /// (as the coordinator does), whatever paths the robots take:
  /// max(cell_chain_ticks, ceil(total_min_ticks / K)). A robot that carried
  /// a removed block straight to its next place would share one walk
  /// between two actions, which total_min_ticks does not allow for.
  int64_t makespan_lower_bound(int32_t robots) const;
};

/// Decomposes a plan into tasks. Carried actions (block reuse) are
/// single-robot only and rejected with std::invalid_argument.
TaskGraph build_task_graph(const Plan& plan, const TaskGraphOptions& options = {});

}  // namespace termes::planner
