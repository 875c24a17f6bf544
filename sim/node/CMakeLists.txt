# termes_world_node: the simulated world as a DDS participant (termes world)
# and the one-host launcher of a whole fleet (termes launch), issue 5. The
# world judges every tick with sim::WorldModel, the schedule checker's code.
add_library(termes_world_node
  src/Launch.cpp
  src/WorldNode.cpp
  src/WorldStateFile.cpp)
add_library(termes::world_node ALIAS termes_world_node)
target_include_directories(termes_world_node PUBLIC include)
target_link_libraries(termes_world_node PUBLIC termes::core termes::dds
  PRIVATE termes::sim termes::planner fmt::fmt termes_warnings)
# termes launch --secure makes its certificates with this script.
set_source_files_properties(src/Launch.cpp PROPERTIES COMPILE_DEFINITIONS
  TERMES_MAKE_CERTS="${PROJECT_SOURCE_DIR}/deploy/security/make-certs.sh")
