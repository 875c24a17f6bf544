#pragma once
#include <cstdint>

#include "termes/planner/TaskGraph.hpp"

namespace termes::planner {

/// The makespan of a team that never got in its own way: list scheduling of
/// the task DAG, as the coordinator allocates, with every trip at its
/// shortest conceivable length (Trip::min_in, min_out) and no robot ever
/// waiting for a cell. A free robot (the one free first) takes the ready
/// task whose first action can come soonest, the more urgent on ties; a
/// task's trips run back to back; an action comes at least a tick after its
/// predecessors' last actions. Not a bound and not a schedule (robots pass
/// through each other), but a yardstick that splits makespan / LB_K: this
/// / LB_K is what the DAG and greedy allocation cost, and makespan / this
/// what waiting for others and walks longer than the shortest conceivable
/// cost (with one robot, only the walks). With one robot it is the sum of
/// the shortest trips, TaskGraph::total_min_ticks.
int64_t uncongested_makespan(const TaskGraph& graph, int32_t robots);

}  // namespace termes::planner
