# termes::render: golden-structure tests of the pictures and the replay page,
# and the replay page in a real headless Chromium.
add_executable(termes_render_tests
  test_render_svg.cpp
  test_render_png.cpp
  test_replay_html.cpp
  test_render_commands.cpp
  test_chart.cpp)
target_link_libraries(termes_render_tests PRIVATE termes::render termes::planner
  GTest::gtest GTest::gtest_main termes_warnings)
target_include_directories(termes_render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(termes_render_tests PRIVATE TERMES_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(termes_render_tests DISCOVERY_TIMEOUT 60)

# Skips itself (GTEST_SKIP) when no chromium is installed.
find_package(nlohmann_json 3 REQUIRED)
add_executable(termes_render_browser_tests test_replay_browser.cpp Chromium.cpp)
target_link_libraries(termes_render_browser_tests PRIVATE termes::render termes::planner
  termes::simulator nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main termes_warnings)
target_include_directories(termes_render_browser_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(termes_render_browser_tests PRIVATE
  TERMES_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(termes_render_browser_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS browser TIMEOUT 180)
