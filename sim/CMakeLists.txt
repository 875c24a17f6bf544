# termes_sim: the world rules and the independent checkers. It depends on
# core only: it must not know how the planner makes plans.
add_library(termes_sim
  src/PlanChecker.cpp
  src/ScheduleChecker.cpp
  src/WorldRules.cpp)
add_library(termes::sim ALIAS termes_sim)
target_include_directories(termes_sim PUBLIC include)
target_link_libraries(termes_sim PUBLIC termes::core PRIVATE fmt::fmt termes_warnings)
