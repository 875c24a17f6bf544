# termes_bench: the paper's tables and the speed targets, shared by
# `termes bench` and the Google Benchmark executable.
add_library(termes_bench src/PaperTables.cpp src/QualityBench.cpp src/RobotsBench.cpp)
target_include_directories(termes_bench PUBLIC include)
target_link_libraries(termes_bench PUBLIC termes::planner termes::sim termes::simulator PRIVATE termes::render fmt::fmt termes_warnings)

if(TERMES_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(termes_microbench src/microbench.cpp)
  target_link_libraries(termes_microbench PRIVATE termes::planner termes::sim benchmark::benchmark termes_warnings)
endif()
