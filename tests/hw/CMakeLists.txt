# Hardware sources against stand-ins: the RPLidar protocol on bytes, an emulated RPLidar on a
# socat pseudo-terminal pair, and video files the tests write with cv::VideoWriter.
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
add_executable(test_hw
  rplidar_emulator.cpp
  test_rplidar_protocol.cpp
  test_rplidar_source.cpp
  test_opencv_camera.cpp)
target_include_directories(test_hw PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_hw PRIVATE clickgo::hw clickgo_test_process opencv_videoio
  opencv_imgproc GTest::gtest_main Threads::Threads clickgo_warnings)
gtest_discover_tests(test_hw DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
