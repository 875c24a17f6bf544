# The live dashboard (issue 6): its server over real sockets with no DDS, the
# page in a real headless Chromium, and (DDS builds) a fleet's coordinator
# serving live progress.
find_package(nlohmann_json 3 REQUIRED)

add_executable(termes_dashboard_tests test_dashboard_server.cpp)
target_link_libraries(termes_dashboard_tests PRIVATE termes::dashboard GTest::gtest
  GTest::gtest_main termes_warnings)
target_include_directories(termes_dashboard_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(termes_dashboard_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
