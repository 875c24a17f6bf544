# termes_core: the shared vocabulary (height maps, grids, plans, file formats)
# that the planner and the independent checkers both speak. No algorithms.
add_library(termes_core
  src/InputError.cpp
  src/JsonCursor.cpp
  src/Plan.cpp
  src/PlanFile.cpp
  src/RandomStructure.cpp
  src/Schedule.cpp
  src/ScheduleFile.cpp
  src/StructureFile.cpp)
add_library(termes::core ALIAS termes_core)
target_include_directories(termes_core PUBLIC include)
target_link_libraries(termes_core PUBLIC Eigen3::Eigen PRIVATE fmt::fmt termes_warnings)
