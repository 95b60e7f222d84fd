if(NOT TARGET clickgo_safety)
  return()
endif()
add_executable(test_safety
  test_velocity_governor.cpp
  test_monitors.cpp
  test_supervisor.cpp)
target_link_libraries(test_safety PRIVATE clickgo::safety GTest::gtest_main clickgo_warnings)
gtest_discover_tests(test_safety DISCOVERY_TIMEOUT 60)
