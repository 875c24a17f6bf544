# termes_robot_agent: robots as DDS participants (issue 5). A RobotDriver
# port between the fleet protocol and a robot, a simulated driver with the
# TERMES action durations, and the agent that runs M robots on one
# participant (termes agent).
add_library(termes_robot_agent
  src/ActionTimes.cpp
  src/Agent.cpp
  src/SimulatedDriver.cpp)
add_library(termes::robot_agent ALIAS termes_robot_agent)
target_include_directories(termes_robot_agent PUBLIC include)
target_link_libraries(termes_robot_agent PUBLIC termes::core termes::dds Threads::Threads
  PRIVATE fmt::fmt termes_warnings)
