# clickgo::hw — real sensors: an RPLidar through its own serial protocol (POSIX termios),
# cameras through OpenCV's VideoCapture. No Qt, no DDS.
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)

add_library(clickgo_hw
  src/rplidar_protocol.cpp
  src/rplidar_source.cpp
  src/serial_port.cpp
  src/serial_baud_linux.cpp
  src/opencv_camera.cpp)
add_library(clickgo::hw ALIAS clickgo_hw)
target_include_directories(clickgo_hw PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clickgo_hw
  PUBLIC clickgo::core clickgo::driver Threads::Threads
  PRIVATE opencv_videoio opencv_imgproc clickgo_warnings)
