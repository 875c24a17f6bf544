# The DDS transport over a real Fast DDS (issue 5). Every test process uses
# the loopback-only profile, its own domain id (TERMES_DDS_TEST_DOMAIN_BASE,
# default 60, plus a fixed offset per test) and a partition named after its
# pid, so parallel ctest runs, even from two build trees, never cross-talk.

# A robot-state writer in a process of its own, for the test that kills it.
add_executable(termes_dds_robot robot_process.cpp)
target_link_libraries(termes_dds_robot PRIVATE termes::dds termes_warnings)

add_executable(termes_dds_tests
  test_action_times.cpp
  test_convert.cpp
  test_topics.cpp
  test_transport.cpp)
target_link_libraries(termes_dds_tests PRIVATE termes::dds termes::sim termes::robot_agent GTest::gtest GTest::gmock GTest::gtest_main fmt::fmt
  termes_warnings)
target_include_directories(termes_dds_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(termes_dds_tests PRIVATE
  TERMES_DDS_ROBOT_PROCESS="$<TARGET_FILE:termes_dds_robot>")
add_dependencies(termes_dds_tests termes_dds_robot)
gtest_discover_tests(termes_dds_tests TEST_PREFIX dds. DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 120)

# The fleet end to end: world, coordinator and agents as processes of the
# termes binary (issue 5). Each test bounds its processes (--max-seconds)
# and its own run time.
add_executable(termes_fleet_tests test_fleet.cpp test_nodes.cpp)
target_link_libraries(termes_fleet_tests PRIVATE termes::dds termes::world_node termes::planner termes::sim
  termes::simulator GTest::gtest GTest::gtest_main fmt::fmt termes_warnings)
target_include_directories(termes_fleet_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(termes_fleet_tests PRIVATE TERMES_EXE="$<TARGET_FILE:termes>"
  TERMES_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_dependencies(termes_fleet_tests termes)
gtest_discover_tests(termes_fleet_tests TEST_PREFIX dds. DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 120)

# DDS Security (issue 7): certificates from deploy/security/make-certs.sh
# into a temporary folder; rogue participants, robots overstepping their
# permissions, and a secure fleet's build. Skipped if openssl is missing.
add_executable(termes_security_tests test_security.cpp)
target_link_libraries(termes_security_tests PRIVATE termes::dds termes::planner termes::sim
  GTest::gtest GTest::gtest_main fmt::fmt termes_warnings)
target_include_directories(termes_security_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(termes_security_tests PRIVATE TERMES_EXE="$<TARGET_FILE:termes>"
  TERMES_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  TERMES_MAKE_CERTS="${PROJECT_SOURCE_DIR}/deploy/security/make-certs.sh")
add_dependencies(termes_security_tests termes)
gtest_discover_tests(termes_security_tests TEST_PREFIX dds. DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 120)

# Several hosts: world and coordinator in one network namespace, agents in
# another, over veth with the discovery-server profile. Skipped (and says
# so) where namespaces cannot be made.
add_test(NAME dds.fleet.multi_host
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/multi_host.sh $<TARGET_FILE:termes>
    ${PROJECT_SOURCE_DIR}/data ${PROJECT_SOURCE_DIR}/deploy/profiles)
set_tests_properties(dds.fleet.multi_host PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
