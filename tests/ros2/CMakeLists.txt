# ROS 2 driver tests: real Fast DDS participants on domains 2..19 (loopback only), each test
# process in a namespace of its own; the raw peers use the generated ROS 2 types directly.
# test_robot_process.cpp runs the clickgo-ros2-robot program itself as a child process.
add_executable(test_ros2
  test_drivers.cpp
  test_sim_robot.cpp
  test_sim_robot_stepped.cpp
  test_robot_process.cpp)
target_link_libraries(test_ros2 PRIVATE clickgo::ros2 clickgo::ros2_sim clickgo_ros2_idl opencv_imgcodecs
  clickgo_test_process GTest::gtest_main clickgo_warnings)
target_compile_definitions(test_ros2 PRIVATE
  CLICKGO_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../.."
  CLICKGO_ROS2_ROBOT_BIN="$<TARGET_FILE:clickgo-ros2-robot>")
add_dependencies(test_ros2 clickgo-ros2-robot)
gtest_discover_tests(test_ros2
  PROPERTIES ENVIRONMENT "SKIP_DEFAULT_XML=1" LABELS ros2 TIMEOUT 120
  DISCOVERY_TIMEOUT 30)
