# termes_coordinator: the coordinator core (task allocation, space-time trip
# planning, reservations). Plain C++: the simulator and the DDS node drive
# the same code.
add_library(termes_coordinator
  src/Build.cpp
  src/Coordinator.cpp
  src/Reservations.cpp
  src/Trains.cpp
  src/TripPlanner.cpp)
add_library(termes::coordinator ALIAS termes_coordinator)
target_include_directories(termes_coordinator PUBLIC include)
target_link_libraries(termes_coordinator PUBLIC termes::core termes::planner termes::sim PRIVATE fmt::fmt termes_warnings)
if(TERMES_WITH_DDS)
  add_subdirectory(node)
endif()
