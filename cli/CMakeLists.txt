add_executable(termes main.cpp)
target_link_libraries(termes PRIVATE termes::planner termes::sim termes::simulator termes::render termes_bench CLI11::CLI11 fmt::fmt termes_warnings)
target_compile_definitions(termes PRIVATE TERMES_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
if(TERMES_WITH_DDS)
  # The fleet's subcommands (world, coordinator, agent, launch).
  target_link_libraries(termes PRIVATE termes::world_node termes::coordinator_node
    termes::robot_agent termes::dds)
  target_compile_definitions(termes PRIVATE TERMES_WITH_DDS)
endif()
