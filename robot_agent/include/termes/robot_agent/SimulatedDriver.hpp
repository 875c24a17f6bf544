#pragma once
#include "termes/robot_agent/ActionTimes.hpp"
#include "termes/robot_agent/RobotDriver.hpp"

namespace termes::robot_agent {

/// A robot that is only a clock: each action takes its TERMES duration
/// (time_action) times `time_scale` of wall time (0: no time at all), and
/// an action that no robot could do (a move to a cell that is not a
/// neighbour, a climb of more than one block, entering an interior cell)
/// fails without changing anything. The world node, not this driver,
/// applies actions to the heights.
class SimulatedDriver : public RobotDriver {
 public:
  SimulatedDriver(ActionTimes times, double time_scale) : times_(times), scale_(time_scale) {}

  DriverOutcome execute(const DriverCommand& command, const std::atomic<bool>& stop) override;
  std::string describe() const override;

  const Pose& pose() const { return pose_; }

 private:
  ActionTimes times_;
  double scale_;
  Pose pose_;
};

}  // namespace termes::robot_agent
