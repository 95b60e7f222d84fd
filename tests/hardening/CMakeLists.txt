# Hostile configuration files through the real programs: a FIFO, a device, a directory, a
# dangling link, an oversized file, a duplicate key, an unknown key, each refused at once.
if(NOT TARGET clickgo-project OR NOT TARGET clickgo-agent)
  return()
endif()
add_executable(test_hostile_files test_hostile_files.cpp)
target_link_libraries(test_hostile_files PRIVATE clickgo::core clickgo_test_process
  GTest::gtest_main clickgo_warnings)
target_compile_definitions(test_hostile_files PRIVATE
  CLICKGO_PROJECT_BIN="$<TARGET_FILE:clickgo-project>"
  CLICKGO_AGENT_BIN="$<TARGET_FILE:clickgo-agent>"
  CLICKGO_TEST_RESOURCES="${CLICKGO_RESOURCE_DIR}")
add_dependencies(test_hostile_files clickgo-project clickgo-agent)
gtest_discover_tests(test_hostile_files DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "SKIP_DEFAULT_XML=1" LABELS hardening TIMEOUT 120)
