# termes_coordinator_node: the coordinator core driven over Fast DDS
# (termes coordinator, issue 5). It drives coordinator::Build, the class the
# simulator drives; only the transport is new.
add_library(termes_coordinator_node src/CoordinatorNode.cpp)
add_library(termes::coordinator_node ALIAS termes_coordinator_node)
target_include_directories(termes_coordinator_node PUBLIC include)
target_link_libraries(termes_coordinator_node PUBLIC termes::coordinator termes::dds termes::dashboard
  termes::robot_agent termes::simulator PRIVATE termes::sim termes::planner fmt::fmt termes_warnings)
