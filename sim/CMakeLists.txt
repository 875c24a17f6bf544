# termes_sim: the world rules and the independent checkers. It depends on
# core only: it must not know how the planner makes plans.
add_library(termes_sim
  src/PlanChecker.cpp
  src/RestartSafety.cpp
  src/ScheduleChecker.cpp
  src/WorldModel.cpp
  src/WorldRules.cpp)
add_library(termes::sim ALIAS termes_sim)
target_include_directories(termes_sim PUBLIC include)
target_link_libraries(termes_sim PUBLIC termes::core PRIVATE fmt::fmt termes_warnings)

# termes_simulator: a team of robots run in ticks by the coordinator core. A
# separate library, so that the checkers above stay blind to the coordinator.
add_library(termes_simulator src/CheckedPlan.cpp src/MakespanObjective.cpp src/Simulator.cpp)
add_library(termes::simulator ALIAS termes_simulator)
target_include_directories(termes_simulator PUBLIC include)
target_link_libraries(termes_simulator PUBLIC termes::coordinator termes::core PRIVATE termes::sim termes::planner termes_warnings)
if(TERMES_WITH_DDS)
  add_subdirectory(node)
endif()
