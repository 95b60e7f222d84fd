# End to end: the real console under xvfb-run, a real clickgo-agent on the simulator, real X
# events (xdotool) and screenshots (ImageMagick import) kept in artefacts/. Skips (code 77)
# with its reason when clickgo-agent is not built.
if(NOT TARGET clickgo-console)
  return()
endif()
find_program(CLICKGO_XVFB_RUN xvfb-run)
if(NOT CLICKGO_XVFB_RUN)
  message(STATUS "xvfb-run not found: console end-to-end test disabled")
  return()
endif()
add_executable(test_console_e2e test_console_e2e.cpp e2e_util.hpp e2e_util.cpp)
target_link_libraries(test_console_e2e PRIVATE clickgo::core GTest::gtest yaml-cpp
  nlohmann_json::nlohmann_json ${OpenCV_LIBS} Threads::Threads clickgo_warnings)
target_compile_definitions(test_console_e2e PRIVATE
  CLICKGO_E2E_BIN_DIR="${CLICKGO_RUNTIME_DIR}"
  CLICKGO_E2E_RESOURCE_DIR="${CLICKGO_RESOURCE_DIR}"
  CLICKGO_E2E_ARTEFACT_DIR="${CMAKE_CURRENT_BINARY_DIR}/artefacts")
add_dependencies(test_console_e2e clickgo-console)
add_test(NAME console_e2e
  COMMAND ${CLICKGO_XVFB_RUN} -a -s "-screen 0 1400x900x24" $<TARGET_FILE:test_console_e2e>)
set_tests_properties(console_e2e PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400 LABELS "e2e;console"
  RUN_SERIAL TRUE)

# Two consoles on one agent, side by side: one drives, one watches, the watcher takes over
# when the driver dies (Ctrl+T).
add_executable(test_console_control_e2e test_console_control_e2e.cpp e2e_util.hpp e2e_util.cpp)
target_link_libraries(test_console_control_e2e PRIVATE GTest::gtest nlohmann_json::nlohmann_json
  Threads::Threads clickgo_warnings)
target_compile_definitions(test_console_control_e2e PRIVATE
  CLICKGO_E2E_BIN_DIR="${CLICKGO_RUNTIME_DIR}"
  CLICKGO_E2E_RESOURCE_DIR="${CLICKGO_RESOURCE_DIR}"
  CLICKGO_E2E_ARTEFACT_DIR="${CMAKE_CURRENT_BINARY_DIR}/artefacts")
add_dependencies(test_console_control_e2e clickgo-console)
add_test(NAME console_control_e2e
  COMMAND ${CLICKGO_XVFB_RUN} -a -s "-screen 0 2240x820x24"
          $<TARGET_FILE:test_console_control_e2e>)
set_tests_properties(console_control_e2e PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
  LABELS "e2e;console" RUN_SERIAL TRUE)
