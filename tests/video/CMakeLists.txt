# clickgo::video tests: the H.264 stream contract (Annex B access units, keyframes, IDR
# period, rate control, sizes), JPEG, decoding (mid-stream start, bad bytes), on simulator
# camera frames and noisy synthetic ones. bench_video prints the figures (not run by ctest).
add_library(clickgo_video_test_support STATIC video_test_support.cpp)
target_include_directories(clickgo_video_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(clickgo_video_test_support
  PUBLIC clickgo::video
  PRIVATE clickgo::sim opencv_imgproc clickgo_warnings)
target_compile_definitions(clickgo_video_test_support PRIVATE
  CLICKGO_RESOURCE_DIR="${CLICKGO_RESOURCE_DIR}")

add_executable(test_video
  test_annexb.cpp
  test_settings.cpp
  test_jpeg.cpp
  test_h264.cpp
  test_decoder.cpp)
# opencv_videoio only for its FFmpeg backend: libavcodec as a second, independent decoder of
# the stream in one test (skipped without it). The library itself never links libavcodec.
target_link_libraries(test_video PRIVATE clickgo_video_test_support opencv_imgproc
  opencv_videoio GTest::gtest_main clickgo_warnings)
gtest_discover_tests(test_video DISCOVERY_TIMEOUT 60)

add_executable(bench_video bench_video.cpp)
target_link_libraries(bench_video PRIVATE clickgo_video_test_support clickgo_warnings)
