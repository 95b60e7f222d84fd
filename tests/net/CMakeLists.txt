# Network tests: ImpairedNetwork (namespaces behind NAT, delay, loss, bandwidth caps) checked
# against what it claims. They need root (skipped otherwise), run alone (RUN_SERIAL: the
# figures are timings) and carry the label net: `ctest -L net`.
if(TARGET clickgo_test_net)
  add_executable(test_net
    net_probe.cpp
    test_topology.cpp
    test_impairments.cpp)
  target_include_directories(test_net PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_net PRIVATE clickgo_test_net GTest::gtest_main clickgo_warnings)
  gtest_discover_tests(test_net
    PROPERTIES LABELS net RUN_SERIAL TRUE TIMEOUT 60
    DISCOVERY_TIMEOUT 30)

  # The product through the impaired network: a console stand-in over a link profile, and
  # the agent binary, each in its namespace.
  if(TARGET clickgo_agent_client AND TARGET clickgo-agent AND TARGET clickgo-relay)
    add_executable(clickgo-test-link-console link_console_main.cpp)
    target_link_libraries(clickgo-test-link-console PRIVATE clickgo::agent_client clickgo::video
      CLI11::CLI11 nlohmann_json::nlohmann_json clickgo_warnings)
    add_executable(test_net_link test_link_e2e.cpp test_relay_e2e.cpp)
    target_include_directories(test_net_link PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(test_net_link PRIVATE clickgo_test_net clickgo_test_process
      nlohmann_json::nlohmann_json GTest::gtest_main clickgo_warnings)
    target_compile_definitions(test_net_link PRIVATE
      CLICKGO_AGENT_BIN="$<TARGET_FILE:clickgo-agent>"
      CLICKGO_LINK_CONSOLE_BIN="$<TARGET_FILE:clickgo-test-link-console>"
      CLICKGO_RELAY_BIN="$<TARGET_FILE:clickgo-relay>")
    add_dependencies(test_net_link clickgo-agent clickgo-test-link-console clickgo-relay)
    gtest_discover_tests(test_net_link
      PROPERTIES LABELS net RUN_SERIAL TRUE TIMEOUT 180 ENVIRONMENT "SKIP_DEFAULT_XML=1"
      DISCOVERY_TIMEOUT 30)
  endif()
endif()
