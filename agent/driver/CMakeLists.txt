# Header-only: the robot driver interface and the injected clock.
add_library(clickgo_driver INTERFACE)
add_library(clickgo::driver ALIAS clickgo_driver)
target_include_directories(clickgo_driver INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clickgo_driver INTERFACE clickgo::core ${OpenCV_LIBS})
