# clickgo::sim — the built-in simulator of docs/CONTRACT.md §Simulator and noise profiles
# (world file, differential drive, lidar, camera renderer, movers, noise draw). Split by
# concern; see src/.
add_library(clickgo_sim STATIC
  src/world.cpp
  src/world_load.cpp
  src/world_write.cpp
  src/noise.cpp
  src/scene.cpp
  src/physics.cpp
  src/lidar.cpp
  src/camera_render.cpp
  src/simulator.cpp)
add_library(clickgo::sim ALIAS clickgo_sim)
target_include_directories(clickgo_sim
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(clickgo_sim
  PUBLIC clickgo::core clickgo::driver opencv_core opencv_imgproc opencv_calib3d opencv_imgcodecs
  PRIVATE yaml-cpp clickgo_warnings)
