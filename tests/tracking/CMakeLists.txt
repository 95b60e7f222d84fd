if(NOT TARGET clickgo_tracking)
  return()
endif()
add_executable(test_tracking test_people_tracker.cpp test_yield.cpp)
target_link_libraries(test_tracking PRIVATE clickgo::tracking clickgo::safety GTest::gtest_main
  clickgo_warnings)
gtest_discover_tests(test_tracking DISCOVERY_TIMEOUT 60)
