find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and property tests of the libraries (no middleware).
add_executable(termes_tests
  test_structure_file.cpp
  test_plan_file.cpp
  test_plan_checker.cpp
  test_workspace.cpp
  test_spanning_trees.cpp
  test_marker_lists.cpp
  test_planner_properties.cpp
  test_exact_solver.cpp
  test_tree_search.cpp
  test_lower_bounds.cpp
  test_reuse_and_reconfiguration.cpp
  test_schedule_file.cpp
  test_task_graph.cpp
  test_uncongested_schedule.cpp
  test_trimmed_workspace.cpp
  test_coordinator.cpp
  test_world_model.cpp
  test_schedule_checker.cpp)
target_link_libraries(termes_tests PRIVATE termes::planner termes::sim termes::simulator GTest::gtest GTest::gmock GTest::gtest_main
  fmt::fmt termes_warnings)
target_include_directories(termes_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(termes_tests PRIVATE TERMES_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(termes_tests DISCOVERY_TIMEOUT 60)

# The command line, end to end: exit codes, messages, files.
add_test(NAME cli.end_to_end
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:termes> ${PROJECT_SOURCE_DIR}/data)

# The DDS fleet: real participants on a loopback-only profile.
if(TERMES_WITH_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dds/CMakeLists.txt)
  add_subdirectory(dds)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
# Fault injection on the DDS fleet (label faults).
if(TERMES_WITH_DDS)
  add_subdirectory(faults)
endif()
# The live dashboard: its server with no DDS, the page in Chromium, a fleet serving it.
add_subdirectory(dashboard)
