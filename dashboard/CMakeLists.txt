# termes_dashboard: the live dashboard's web server (issue 6), plain C++ over
# Boost.Beast with no middleware: a node pushes JSON snapshots and events into
# it and registers the commands it accepts. The page draws with the replay
# page's grid view script (termes::render).
find_package(nlohmann_json 3 REQUIRED)

# The page is edited as a real HTML file and compiled in as bytes.
set(TERMES_DASHBOARD_PAGE ${CMAKE_CURRENT_SOURCE_DIR}/src/dashboard.html)
set(TERMES_DASHBOARD_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/DashboardPage.hpp)
termes_embed_file(${TERMES_DASHBOARD_PAGE} ${TERMES_DASHBOARD_HEADER} kDashboardPage
  "Embedding the dashboard page")

add_library(termes_dashboard src/Dashboard.cpp ${TERMES_DASHBOARD_HEADER})
add_library(termes::dashboard ALIAS termes_dashboard)
target_include_directories(termes_dashboard PUBLIC include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(termes_dashboard PUBLIC nlohmann_json::nlohmann_json Boost::headers
  Threads::Threads PRIVATE termes::render fmt::fmt termes_warnings)
