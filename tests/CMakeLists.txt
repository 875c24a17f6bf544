find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(termes_tests
  test_structure_file.cpp)
target_link_libraries(termes_tests PRIVATE termes::planner termes::sim GTest::gtest GTest::gtest_main fmt::fmt termes_warnings)
target_compile_definitions(termes_tests PRIVATE TERMES_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(termes_tests DISCOVERY_TIMEOUT 60)
