# The DDS fleet's wire types and transport (issue 5).
#
# termes_msgs: the C++ types fastddsgen generates from termes/msg/*.idl, at
# build time, into the build tree (generated code is never committed).
# termes_dds: topic names and QoS (Topics.hpp), the participant, and one
# conversion pair per message between the wire types and plain termes
# structs. Nothing outside the DDS nodes and their tests links these.

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(TERMES_MSGS ActionResult Assignment BuildProgress CoordinatorPresence RobotState WorldState)
set(msgs_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(msgs_dir ${msgs_root}/termes/msg)
file(MAKE_DIRECTORY ${msgs_dir})  # fastddsgen refuses an output directory that does not exist

set(msgs_sources)
foreach(msg IN LISTS TERMES_MSGS)
  set(idl ${CMAKE_CURRENT_SOURCE_DIR}/termes/msg/${msg}.idl)
  set(out ${msgs_dir}/${msg}.h ${msgs_dir}/${msg}.cxx
          ${msgs_dir}/${msg}PubSubTypes.h ${msgs_dir}/${msg}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${msgs_dir}
    COMMAND ${FASTDDSGEN} -replace -d ${msgs_dir} ${idl}
    DEPENDS ${idl}
    COMMENT "fastddsgen termes/msg/${msg}.idl"
    VERBATIM)
  list(APPEND msgs_sources ${out})
endforeach()

add_library(termes_msgs ${msgs_sources})
add_library(termes::msgs ALIAS termes_msgs)
# SYSTEM: the generated headers are not ours to keep warning-free under -Werror.
target_include_directories(termes_msgs SYSTEM PUBLIC ${msgs_root})
target_link_libraries(termes_msgs PUBLIC fastrtps fastcdr)
set_target_properties(termes_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(termes_dds
  src/Convert.cpp
  src/Node.cpp
  src/Participant.cpp
  src/RobotRoster.cpp
  src/Topics.cpp)
add_library(termes::dds ALIAS termes_dds)
target_include_directories(termes_dds PUBLIC include)
target_link_libraries(termes_dds PUBLIC termes::msgs termes::core fastrtps PRIVATE fmt::fmt termes_warnings)
