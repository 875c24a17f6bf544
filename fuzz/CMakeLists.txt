# Fuzz targets (issue 7): one LLVMFuzzerTestOneInput per input the project
# reads from outside. With TERMES_FUZZ (the `fuzz` preset, clang) each is a
# libFuzzer binary, run by fuzz/run.sh. Without it the same function is
# linked with a replay driver and runs, as the CTest test
# fuzz.replay.<target>, over the checked-in seeds (corpus/<target>) and
# every input that once crashed it (regressions/<target>).
set(fuzz_targets structure plan schedule)
if(TARGET termes_dds)
  list(APPEND fuzz_targets dds)
endif()

set(fuzz_libs_structure termes::core)
set(fuzz_libs_plan termes::core termes::planner termes::sim)
set(fuzz_libs_schedule termes::core termes::sim)
set(fuzz_libs_dds termes::msgs termes::core termes::coordinator termes::planner termes::sim
  fmt::fmt)

foreach(t IN LISTS fuzz_targets)
  if(TERMES_FUZZ)
    add_executable(fuzz_${t} ${t}.cpp)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} ${t}.cpp replay_main.cpp)
    add_test(NAME fuzz.replay.${t}
      COMMAND fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
              ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  endif()
  target_link_libraries(fuzz_${t} PRIVATE ${fuzz_libs_${t}} termes_warnings)
endforeach()
# The conversions are compiled in rather than linked from termes_dds, which
# would bring participants and threads into a target that only decodes.
if(TARGET termes_dds)
  target_sources(fuzz_dds PRIVATE ${PROJECT_SOURCE_DIR}/idl/src/Convert.cpp)
  target_include_directories(fuzz_dds PRIVATE ${PROJECT_SOURCE_DIR}/idl/include)
endif()

# The DDS seeds are generated, not hand-written: fuzz_dds_seeds fuzz/corpus/dds
if(TARGET termes_dds AND NOT TERMES_FUZZ)
  add_executable(fuzz_dds_seeds dds_seeds.cpp)
  target_sources(fuzz_dds_seeds PRIVATE ${PROJECT_SOURCE_DIR}/idl/src/Convert.cpp)
  target_include_directories(fuzz_dds_seeds PRIVATE ${PROJECT_SOURCE_DIR}/idl/include)
  target_link_libraries(fuzz_dds_seeds PRIVATE termes::msgs termes::planner fmt::fmt termes_warnings)
endif()
