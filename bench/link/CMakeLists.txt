# clickgo-link-bench: the link figures (LAN, WAN, both behind NAT through the relay) through
# the test network of tests/support. Needs the test targets (BUILD_TESTING) and root to run.
if(TARGET clickgo_test_net AND TARGET clickgo-test-link-console AND TARGET clickgo-relay)
  add_executable(clickgo-link-bench bench_link.cpp)
  target_link_libraries(clickgo-link-bench PRIVATE clickgo_test_net CLI11::CLI11
    nlohmann_json::nlohmann_json clickgo_warnings)
  target_compile_definitions(clickgo-link-bench PRIVATE
    CLICKGO_AGENT_BIN="$<TARGET_FILE:clickgo-agent>"
    CLICKGO_RELAY_BIN="$<TARGET_FILE:clickgo-relay>"
    CLICKGO_LINK_CONSOLE_BIN="$<TARGET_FILE:clickgo-test-link-console>")
  add_dependencies(clickgo-link-bench clickgo-agent clickgo-relay clickgo-test-link-console)
endif()
