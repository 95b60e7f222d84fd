# libFuzzer targets (clang only: configure with CC=clang CXX=clang++ -DCLICKGO_FUZZ=ON
# -DCLICKGO_SANITIZE=address; scripts/fuzz.sh does it). Every ClickGo library of the tree is
# compiled with -fsanitize=fuzzer-no-link (coverage) next to ASan + UBSan; the targets link
# libFuzzer's main. Corpora: tests/fuzz/corpus/<target>/ (crash inputs stay there as
# regression cases). See docs/HARDENING.md.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CLICKGO_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++")
endif()

function(clickgo_fuzz_target name)
  add_executable(${name} ${name}.cpp fuzz_util.cpp)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    CLICKGO_FUZZ_RESOURCES="${CLICKGO_RESOURCE_DIR}")
  list(APPEND CLICKGO_FUZZ_TARGETS ${name})
  set(CLICKGO_FUZZ_TARGETS ${CLICKGO_FUZZ_TARGETS} PARENT_SCOPE)
endfunction()

find_package(mrpt-config REQUIRED)
set(CLICKGO_FUZZ_TARGETS)
clickgo_fuzz_target(fuzz_robot_config clickgo::core)
clickgo_fuzz_target(fuzz_camera_info clickgo::core)
clickgo_fuzz_target(fuzz_hardware_config clickgo::core)
clickgo_fuzz_target(fuzz_world clickgo::sim)
clickgo_fuzz_target(fuzz_nav_ini clickgo::core mrpt::config)
clickgo_fuzz_target(fuzz_video_decode clickgo::video)

# Inbound DDS samples: raw CDR bytes through the generated types' deserialisation (as Fast
# DDS calls it on receipt), the transport's size limits and conversion, and the agent's
# validation of the commands (validation.cpp compiled in: it needs only the message types).
clickgo_fuzz_target(fuzz_messages clickgo::core clickgo_idl fastrtps fastcdr)
target_sources(fuzz_messages PRIVATE ${CMAKE_SOURCE_DIR}/shared/transport/src/convert.cpp
  ${CMAKE_SOURCE_DIR}/agent/service/src/validation.cpp)
target_include_directories(fuzz_messages PRIVATE ${CMAKE_SOURCE_DIR}/shared/transport/src
  ${CMAKE_SOURCE_DIR}/shared/transport/include ${CMAKE_SOURCE_DIR}/agent/service/include)

add_custom_target(clickgo_fuzz DEPENDS ${CLICKGO_FUZZ_TARGETS})
