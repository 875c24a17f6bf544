#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "termes/coordinator/Coordinator.hpp"
#include "termes/core/Plan.hpp"
#include "termes/core/Schedule.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/planner/TaskGraph.hpp"

namespace termes::coordinator {

/// Settings of a build.
struct BuildOptions {
  planner::TaskGraphOptions tasks;
  CoordinatorOptions coordinator;
  planner::PlannerOptions replanning;  ///< plans the rest of the work when the build resumes
};

/// A build in progress: a plan, its task DAG and a coordinator core, with
/// robots known by their own ids and time counted from the start. It can
/// resume from any state of the world: after a robot vanished, or when the
/// coordinator itself restarted. Resuming drops every promise, takes every
/// robot found on the grid off it first, and goes on with the plan's
/// actions that have not happened, if the plan checker finds them legal
/// from the heights as they are; otherwise it plans the rest afresh
/// (planner::plan_resumption). Either way nothing depends on a promise the
/// lost robot can no longer keep. The simulator and the DDS coordinator
/// node both drive this class.
class Build {
 public:
  Build(Plan plan, BuildOptions options);

  /// A robot joins: in the reservoir, or on `cell` (it is then evacuated).
  void add_robot(int32_t id, int32_t cell = kNobody);
  /// The robot leaves the next time it is back in the reservoir.
  void remove_robot(int32_t id);
  /// Starts over from the world as it is: its heights, and the robots still
  /// there with the cell each stands on (kNobody = in the reservoir). Robots
  /// not listed are gone.
  void resume(const HeightMap& heights, const std::vector<std::pair<int32_t, int32_t>>& robots);

  /// What every robot does in tick now(), with robot ids and ticks as the
  /// caller knows them; then time advances one tick.
  std::vector<ScheduleEvent> step();

  bool finished() const { return core_->finished(); }
  int64_t now() const { return offset_ + core_->now(); }
  const HeightMap& heights() const { return core_->heights(); }
  const Plan& plan() const { return plan_; }
  /// The plan being executed now: the original, or the last resumption's.
  const Plan& current_plan() const { return *current_; }
  const planner::TaskGraph& graph() const { return *graph_; }
  int32_t robots_active() const { return core_->robots_active(); }
  /// The robot is in the build and has not left.
  bool has_robot(int32_t id) const {
    const auto it = index_.find(id);
    return it != index_.end() && core_->active(it->second);
  }
  int64_t trips_left() const { return core_->trips_left(); }
  /// Counters summed over every coordinator core the build has had.
  CoordinatorStats stats() const;
  int64_t resumptions() const { return resumptions_; }

 private:
  void start_core(std::vector<std::pair<int32_t, int32_t>> robots);
  Plan rest_of_work(const HeightMap& heights) const;

  Plan plan_;
  BuildOptions options_;
  std::unique_ptr<Plan> current_;
  std::unique_ptr<planner::TaskGraph> graph_;
  std::unique_ptr<Coordinator> core_;
  std::vector<int32_t> ids_;          // core robot index -> caller's id
  std::map<int32_t, int32_t> index_;  // caller's id -> core robot index
  std::set<int32_t> leaving_;
  int64_t offset_ = 0;
  CoordinatorStats past_;
  int64_t resumptions_ = 0;
};

}  // namespace termes::coordinator
