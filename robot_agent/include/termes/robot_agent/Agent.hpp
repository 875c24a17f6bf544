#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>

#include "termes/dds/Node.hpp"
#include "termes/robot_agent/ActionTimes.hpp"
#include "termes/robot_agent/RobotDriver.hpp"

namespace termes::robot_agent {

/// Settings of termes agent.
struct AgentOptions {
  int32_t first_id = 0;  ///< robots first_id .. first_id + count - 1
  int32_t count = 1;
  double time_scale = 1.0;  ///< wall seconds per modelled second (simulated drivers)
  ActionTimes times;
  dds::NodeOptions node;
  /// A robot publishes its state after every action and at least this often.
  std::chrono::milliseconds state_period{100};
};

/// Makes the driver of robot `robot`.
using DriverFactory = std::function<std::unique_ptr<RobotDriver>(int32_t robot)>;

/// A factory of SimulatedDrivers with the options' times and time scale.
DriverFactory simulated_drivers(const AgentOptions& options);

/// termes agent: `count` robots on one DDS participant, each a keyed
/// instance of the per-robot topics. Each robot announces itself on
/// rt/termes/robot_state, executes the assignments addressed to it through
/// its driver, one at a time, in its own thread, and answers each with an
/// action result (same sequence number) and its new state. An assignment
/// with a sequence number at or below the robot's last executed one is not
/// executed again; its result, if the robot still has it, is sent again.
/// Runs until SIGINT/SIGTERM or the run bound; at the end it disposes of
/// its robots' state instances, so peers see them leave at once. Returns
/// the process exit status: 0 when stopped, 2 for bad options, 3 when DDS
/// cannot be set up (the reason on stderr).
int run_agent(const AgentOptions& options, const DriverFactory& drivers);

}  // namespace termes::robot_agent
