# clickgo::nav — localization (odometry + ICP), goal pipeline, MRPT reactive navigation,
# final approach, and the Controller the agent service and the bench drive.
find_package(mrpt-nav REQUIRED)
find_package(mrpt-slam REQUIRED)
find_package(mrpt-maps REQUIRED)

add_library(clickgo_nav
  src/pose_history.cpp
  src/localizer.cpp
  src/goal_pipeline.cpp
  src/reactive_navigator.cpp
  src/final_approach.cpp
  src/goal_refiner.cpp
  src/local_grid.cpp
  src/passage_guide.cpp
  src/person_yield.cpp
  src/controller.cpp)
add_library(clickgo::nav ALIAS clickgo_nav)
target_include_directories(clickgo_nav PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clickgo_nav
  PUBLIC clickgo::core clickgo::driver clickgo::tracking
  PRIVATE opencv_imgproc mrpt::nav mrpt::slam mrpt::maps spdlog::spdlog clickgo_warnings)
