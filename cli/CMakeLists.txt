add_executable(termes main.cpp)
target_link_libraries(termes PRIVATE termes::planner termes::sim termes::simulator termes_bench CLI11::CLI11 fmt::fmt termes_warnings)
target_compile_definitions(termes PRIVATE TERMES_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
