# The live dashboard (issue 6): its server over real sockets with no DDS, the
# page in a real headless Chromium, and (DDS builds) a fleet's coordinator
# serving live progress.
find_package(nlohmann_json 3 REQUIRED)

add_executable(termes_dashboard_tests test_dashboard_server.cpp)
target_link_libraries(termes_dashboard_tests PRIVATE termes::dashboard GTest::gtest
  GTest::gtest_main termes_warnings)
target_include_directories(termes_dashboard_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(termes_dashboard_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# gcc 12 at -O3 warns that the std::string inside a temporary
# DashboardOptions built from designated initializers may be used
# uninitialized when it is destroyed; it is initialized (a default member
# initializer), and -O2, clang and the sanitizers see nothing. Silenced for
# these two test programs only, so that Release builds with TERMES_WERROR pass.
set(termes_gcc12_o3_false_positive
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-maybe-uninitialized>)
target_compile_options(termes_dashboard_tests PRIVATE ${termes_gcc12_o3_false_positive})

# The page in a real headless Chromium, with the replay tests' driver; skips
# itself (GTEST_SKIP) when no chromium is installed.
add_executable(termes_dashboard_browser_tests test_dashboard_browser.cpp
  ${PROJECT_SOURCE_DIR}/tests/render/Chromium.cpp)
target_link_libraries(termes_dashboard_browser_tests PRIVATE termes::dashboard
  nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main termes_warnings)
target_include_directories(termes_dashboard_browser_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/tests/render)
target_compile_options(termes_dashboard_browser_tests PRIVATE ${termes_gcc12_o3_false_positive})
gtest_discover_tests(termes_dashboard_browser_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS browser TIMEOUT 180)

# A DDS fleet whose coordinator serves the dashboard (domain offsets 40 to 42).
if(TERMES_WITH_DDS AND TARGET termes::coordinator_node)
  add_executable(termes_dashboard_fleet_tests test_dashboard_fleet.cpp
    ${PROJECT_SOURCE_DIR}/tests/render/Chromium.cpp)
  target_link_libraries(termes_dashboard_fleet_tests PRIVATE termes::dashboard termes::dds
    termes::planner nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main fmt::fmt
    termes_warnings)
  target_include_directories(termes_dashboard_fleet_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/render)
  target_compile_definitions(termes_dashboard_fleet_tests PRIVATE TERMES_EXE="$<TARGET_FILE:termes>"
    TERMES_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  add_dependencies(termes_dashboard_fleet_tests termes)
  gtest_discover_tests(termes_dashboard_fleet_tests TEST_PREFIX dds. DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 180)
endif()
