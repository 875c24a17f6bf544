#pragma once
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "termes/dashboard/Dashboard.hpp"
#include "termes/dds/Node.hpp"
#include "termes/planner/TaskGraph.hpp"
#include "termes/robot_agent/ActionTimes.hpp"
#include "termes/sim/Simulator.hpp"

namespace termes::coordinator_node {

/// Settings of termes coordinator.
struct CoordinatorNodeOptions {
  std::string input;          ///< a structure file or a termes-plan/1 file
  std::string tree = "rmst";  ///< tree strategy for a structure (as termes sim)
  planner::TaskGraphOptions tasks;
  /// The order free robots take ready tasks in. Faster simulates the plan
  /// with the robots there at the start (at least expect_robots) in both
  /// orders and keeps the shorter.
  sim::TaskOrder order = sim::TaskOrder::Faster;
  int32_t expect_robots = 0;
  /// Give up after this many ticks (0: 4 x the plan's one-robot ticks +
  /// 1000 after every start or resumption, as termes sim does).
  int64_t max_ticks = 0;
  dds::NodeOptions node;
  int32_t coordinator_id = 0;
  /// A robot not heard from for this long is lost (liveliness usually tells
  /// after about a second).
  std::chrono::milliseconds silence{3000};
  /// The timing model behind the summary's makespan_seconds.
  robot_agent::ActionTimes times;
  /// If set, the events it issued are written here as termes-schedule/1,
  /// after the schedule checker has passed them, when the whole build ran
  /// under this coordinator with no robot lost.
  std::string schedule;
  /// If set, serve the live dashboard here (termes::dashboard): the world's
  /// heights, the robots, tasks, progress and reassignment events.
  std::optional<dashboard::HttpAddress> http;
  /// The dashboard's token for POST /api/pause and /api/resume; empty: read
  /// TERMES_HTTP_TOKEN, and if that is empty too, the dashboard is read-only.
  std::string http_token;
};

/// termes coordinator: plans the input (or checks the given plan), waits
/// for the world state, and drives coordinator::Build over DDS in lockstep
/// ticks. Each tick it publishes one assignment per event, then waits for
/// every matching action result and for the world to settle the tick; an
/// action counts only when its result arrives. Robots join when their state
/// first appears, mid-build too. A robot that is lost (liveliness, disposal
/// or silence) makes it wait for the world to settle, then resume from the
/// world's heights with the robots left; a restarted coordinator resumes
/// the same way from the world state, continuing each robot's sequence
/// numbers. Prints one summary line on stdout when the target stands.
/// With `http`, it also serves the live dashboard, where a client with the
/// token can pause the issuing of new ticks (the tick in flight completes;
/// robots wait in place) and resume it.
/// It says it is there on rt/termes/coordinator_presence, and refuses to
/// run (exit status 2, before it publishes anything of the build) when
/// another coordinator is on the same domain and partition that is
/// assigning already or, if neither is, started first.
/// Exit status: 0 built; 2 bad input (or a world of another size, or
/// another coordinator on the domain); 3
/// internal error (an illegal plan, a rejected tick, a wrong final
/// structure); 4 stopped or out of time before the build was done.
int run_coordinator(const CoordinatorNodeOptions& options);

}  // namespace termes::coordinator_node
