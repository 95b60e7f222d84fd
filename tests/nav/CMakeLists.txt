# Navigation tests: real MRPT (ICP, reactive navigator), real simulator.
add_executable(test_nav
  nav_fixture.cpp
  test_pose_history.cpp
  test_localizer.cpp
  test_goal_pipeline.cpp
  test_navigation.cpp
  test_goal_refiner.cpp
  test_bench_report.cpp
  test_control_cycle.cpp
  test_bench_ros2.cpp
  test_suite.cpp
  test_local_grid.cpp
  test_passages.cpp
  test_person_yield.cpp
  test_people_sim.cpp)
target_compile_definitions(test_nav PRIVATE
  CLICKGO_TEST_RESOURCES="${CLICKGO_RESOURCE_DIR}"
  CLICKGO_NAV_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(test_nav PRIVATE clickgo_bench_lib clickgo_bench_ros2 clickgo::nav clickgo::sim
  GTest::gtest_main clickgo_warnings)
gtest_discover_tests(test_nav DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
