if(NOT TARGET clickgo_agent_service)
  return()
endif()
# Pure parts: command line and message validation.
add_executable(test_agent_unit test_agent_options.cpp test_validation.cpp
  test_control_arbiter.cpp test_video_adapter.cpp)
target_link_libraries(test_agent_unit PRIVATE clickgo::agent_service GTest::gtest_main
  clickgo_warnings)
gtest_discover_tests(test_agent_unit DISCOVERY_TIMEOUT 60)

# A console stand-in process (heartbeats, optional joystick stream) to SIGKILL in tests.
add_executable(clickgo-test-console test_console_main.cpp)
target_link_libraries(clickgo-test-console PRIVATE clickgo::agent_client clickgo_warnings)

# A real agent (in-process service, and the real binary) and a real client on private domains.
add_executable(test_agent_dds test_agent_dds.cpp test_agent_process.cpp test_attacks.cpp
  test_agent_security.cpp test_agent_hardware.cpp test_agent_ros2.cpp test_agent_video.cpp
  test_agent_link.cpp
  agent_test_util.cpp)
target_link_libraries(test_agent_dds PRIVATE clickgo::agent_service clickgo::agent_client
  clickgo::ros2_sim clickgo::video clickgo_test_process GTest::gtest_main clickgo_warnings)
# The ROS 2 chain test builds the hardware parts as the agent's main does (internal header).
target_include_directories(test_agent_dds PRIVATE ${CMAKE_SOURCE_DIR}/agent/service/src)
target_compile_definitions(test_agent_dds PRIVATE
  CLICKGO_AGENT_BIN="$<TARGET_FILE:clickgo-agent>"
  CLICKGO_TEST_CONSOLE_BIN="$<TARGET_FILE:clickgo-test-console>"
  CLICKGO_TEST_RESOURCES="${CLICKGO_RESOURCE_DIR}"
  CLICKGO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_agent_dds clickgo-agent clickgo-test-console)
gtest_discover_tests(test_agent_dds DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "SKIP_DEFAULT_XML=1" RUN_SERIAL TRUE TIMEOUT 240)
