# termes_render: pictures of structures, plans and schedules (SVG, and PNG
# through librsvg and cairo), and the self-contained HTML replay of a
# schedule. Plain functions over the core types; the command line only calls
# run_render() and run_replay().
find_package(PkgConfig REQUIRED)
pkg_check_modules(TERMES_RSVG REQUIRED IMPORTED_TARGET librsvg-2.0>=2.52 cairo)

# The replay page is edited as a real HTML file and compiled in as bytes.
set(TERMES_REPLAY_PAGE ${CMAKE_CURRENT_SOURCE_DIR}/src/replay.html)
set(TERMES_REPLAY_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/ReplayPage.hpp)
termes_embed_file(${TERMES_REPLAY_PAGE} ${TERMES_REPLAY_HEADER} kReplayPage
  "Embedding the replay page")
# The grid view script, shared by the replay page and the live dashboard.
set(TERMES_GRID_VIEW_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/src/grid_view.js)
set(TERMES_GRID_VIEW_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/GridViewScript.hpp)
termes_embed_file(${TERMES_GRID_VIEW_SCRIPT} ${TERMES_GRID_VIEW_HEADER} kGridViewScript
  "Embedding the grid view script")

add_library(termes_render
  src/Chart.cpp
  src/Commands.cpp
  src/Png.cpp
  src/Replay.cpp
  src/Scene.cpp
  src/Svg.cpp
  ${TERMES_REPLAY_HEADER}
  ${TERMES_GRID_VIEW_HEADER})
add_library(termes::render ALIAS termes_render)
target_include_directories(termes_render PUBLIC include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(termes_render PUBLIC termes::core
  PRIVATE PkgConfig::TERMES_RSVG fmt::fmt termes_warnings)
