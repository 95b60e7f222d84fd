# clickgo-bench (docs/CONTRACT.md §Bench command line): trial runner library (tests link it)
# and a thin main.
add_library(clickgo_bench_lib STATIC src/runner.cpp src/paper.cpp src/suite.cpp
  src/suite_worlds.cpp)
target_include_directories(clickgo_bench_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clickgo_bench_lib
  PUBLIC clickgo::cycle clickgo::nav clickgo::sim nlohmann_json::nlohmann_json
  PRIVATE clickgo_warnings)

add_executable(clickgo-bench src/main.cpp)
target_link_libraries(clickgo-bench PRIVATE clickgo_bench_lib CLI11::CLI11 spdlog::spdlog
  clickgo_warnings)

# clickgo-bench --via ros2: the trials through the ROS 2 wire (simulated ROS 2 robot, the
# agent's ROS 2 drivers).
add_library(clickgo_bench_ros2 STATIC src/ros2_rig.cpp)
target_link_libraries(clickgo_bench_ros2
  PUBLIC clickgo_bench_lib
  PRIVATE clickgo::ros2 clickgo::ros2_sim clickgo::hardware clickgo_warnings)
target_link_libraries(clickgo-bench PRIVATE clickgo_bench_ros2)
