# clickgo::tracking — people (moving obstacles) found in lidar scans, followed with a velocity
# in the odometry frame and predicted ahead. Pure: Eigen and the driver's scan type.
add_library(clickgo_tracking STATIC src/people_tracker.cpp)
add_library(clickgo::tracking ALIAS clickgo_tracking)
target_include_directories(clickgo_tracking PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clickgo_tracking
  PUBLIC clickgo::core clickgo::driver
  PRIVATE clickgo_warnings)
