cmake_minimum_required(VERSION 3.22)
project(termes VERSION 0.1.0 LANGUAGES CXX)

# termes: planning and coordination for teams of TERMES construction robots.
# The core libraries (core, planner, sim) are plain C++; only node executables
# will touch middleware.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TERMES_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(TERMES_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TERMES_BUILD_BENCH "Build the Google Benchmark executables" ON)
option(TERMES_WITH_DDS "Build the Fast DDS fleet: idl types, coordinator and agent nodes" ON)
option(TERMES_FUZZ "Build the fuzz targets as libFuzzer binaries (clang; the fuzz preset)" OFF)

add_library(termes_warnings INTERFACE)
target_compile_options(termes_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion
  # Options structs are aggregates with defaults; leaving members out is the point.
  -Wno-missing-field-initializers)
if(TERMES_WERROR)
  target_compile_options(termes_warnings INTERFACE -Werror)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

# Compiles INPUT into a header OUTPUT holding its bytes as NAME (pages and
# scripts are edited as real files; render/EmbedFile.cmake does the work).
function(termes_embed_file input output name comment)
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${output} -DNAME=${name}
            -P ${PROJECT_SOURCE_DIR}/render/EmbedFile.cmake
    DEPENDS ${input} ${PROJECT_SOURCE_DIR}/render/EmbedFile.cmake
    COMMENT "${comment}"
    VERBATIM)
endfunction()

add_subdirectory(core)
add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(coordinator)
add_subdirectory(render)
add_subdirectory(dashboard)
if(TERMES_WITH_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/idl/CMakeLists.txt)
  add_subdirectory(idl)
  add_subdirectory(robot_agent)
endif()
add_subdirectory(bench)
add_subdirectory(cli)

if(TERMES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The fuzz targets: libFuzzer binaries with TERMES_FUZZ, else replay tests
# of their seeds and regressions in the ordinary suite.
if(TERMES_FUZZ OR TERMES_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
