# clickgo::hardware — a real robot as one RobotDriver (base, lidar, camera, joints from the
# hardware file), its start-up report and stream staleness. No DDS, no device code: the
# sources are the ros2 and hw libraries'.
add_library(clickgo_hardware STATIC src/hardware_driver.cpp)
add_library(clickgo::hardware ALIAS clickgo_hardware)
target_include_directories(clickgo_hardware PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clickgo_hardware PUBLIC clickgo::driver PRIVATE clickgo_warnings)
