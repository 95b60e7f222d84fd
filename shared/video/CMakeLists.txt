# clickgo::video — picture codecs of the clickgo/video topic: JPEG (OpenCV) and H.264
# (openh264, BSD licence). No Qt, no DDS. See include/clickgo/video/encoder.hpp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OPENH264 REQUIRED IMPORTED_TARGET openh264)

add_library(clickgo_video STATIC
  src/annexb.cpp
  src/encoder.cpp
  src/h264_encoder.cpp
  src/decoder.cpp)
add_library(clickgo::video ALIAS clickgo_video)
target_include_directories(clickgo_video
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(clickgo_video
  PUBLIC opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs PkgConfig::OPENH264 clickgo_warnings)
