#pragma once
#include <chrono>
#include <cstdint>
#include <string>

#include "termes/core/HeightMap.hpp"
#include "termes/dds/Node.hpp"

namespace termes::world_node {

/// Settings of termes world.
struct WorldOptions {
  std::string input;  ///< a structure file or a termes-plan/1 file
  dds::NodeOptions node;
  int32_t world_id = 0;
  /// Write the state here after every tick, and start from it if it exists.
  std::string state_file;
  /// A robot not heard from for this long is gone (liveliness usually
  /// tells sooner, after about a second).
  std::chrono::milliseconds silence{3000};
  /// A tick whose assignments stopped coming this long ago, short of the
  /// count they announced, is settled with those seen (its coordinator
  /// died while publishing it).
  std::chrono::milliseconds orphan_timeout{10000};
};

/// The heights a build starts from and must end with, on its workspace.
struct WorldStart {
  HeightMap start;
  HeightMap target;
};
/// What `input` (a structure, or a plan file, told apart by its first
/// byte) asks for: a structure is built from empty on its padded
/// workspace (planner::compute_workspace), a plan from its own start.
/// Throws InputError.
WorldStart world_start(const std::string& input);

/// termes world: the simulated physical world, the fleet's source of truth.
/// It learns from rt/termes/assignment which robots act in each tick and
/// what, and from rt/termes/action_result how each action ended. Once every
/// robot assigned in tick t has answered, or vanished (its robot state lost
/// its liveliness, was disposed, or fell silent), it applies the done
/// actions of tick t jointly through sim::WorldModel::apply_tick: an
/// illegal tick is refused whole, loudly (stderr names tick, robot and
/// rule), and counted in `rejected`. A vanished robot leaves the grid and
/// loses its block. A duplicated result is ignored. After every tick it
/// publishes rt/termes/world_state (heights, version, next tick, rejected,
/// robots) and, with a state file, saves itself. Runs until SIGINT/SIGTERM
/// or the run bound, then prints one summary line on stdout. Returns the
/// exit status: 0 stopped, 2 bad input, 3 DDS failure.
int run_world(const WorldOptions& options);

}  // namespace termes::world_node
