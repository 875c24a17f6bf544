# Fault injection (issue 7, part 5): the fleet as real processes under
# lost packets, partitions and SIGKILLs, judged by termes_fault_check from
# the world's durable record (state file and journal). Each test writes
# its measured figures to ${CMAKE_BINARY_DIR}/reliability/<test>.txt for
# `make reliability`. Label `faults`. The two network tests need root,
# ip(8) and /dev/net/tun (termes_fault_link joins two namespaces), hold a
# lock so they never overlap, and skip (exit 77, saying why) where they
# cannot make their network.
if(NOT TERMES_WITH_DDS)
  return()
endif()
# Their bounds (run times, detection and resume waits) assume nodes at full
# speed; under a sanitizer (make test-asan, test-tsan) they are several times
# slower, so the fault tests run in ordinary builds only.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  message(STATUS "tests/faults: not registered in a sanitizer build")
  return()
endif()

add_executable(termes_fault_check fault_check.cpp)
target_link_libraries(termes_fault_check PRIVATE termes::world_node termes::planner termes::sim
  termes::core termes_warnings)
add_executable(termes_fault_link fault_link.cpp)
target_link_libraries(termes_fault_link PRIVATE termes_warnings)

set(TERMES_FAULT_RESULTS ${CMAKE_BINARY_DIR}/reliability)
set(TERMES_FAULT_DOMAIN_BASE 180 CACHE STRING "first DDS domain id of the fault tests")
foreach(test packet_loss partition agent_kills coordinator_restart world_restart checker_selftest
    late_world lost_assignment)
  list(LENGTH _fault_tests _fault_n)
  list(APPEND _fault_tests ${test})
  math(EXPR domain "${TERMES_FAULT_DOMAIN_BASE} + ${_fault_n}")
  add_test(NAME faults.${test}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${test}.sh $<TARGET_FILE:termes>
      $<TARGET_FILE:termes_fault_check> $<TARGET_FILE:termes_fault_link> ${PROJECT_SOURCE_DIR}/data
      ${PROJECT_SOURCE_DIR}/deploy/profiles ${TERMES_FAULT_RESULTS} ${domain})
  set_tests_properties(faults.${test} PROPERTIES LABELS faults TIMEOUT 120 SKIP_RETURN_CODE 77)
endforeach()
set_tests_properties(faults.packet_loss faults.partition PROPERTIES RESOURCE_LOCK termes_netns)
