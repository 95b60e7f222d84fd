# Simulator tests: world files, lidar, camera, drive, odometry, collisions, movers, rates.
# Everything real: the webot preset through core's loader, OpenCV as the projection reference.
add_executable(test_sim
  test_world_load.cpp
  test_lidar.cpp
  test_camera.cpp
  test_drive.cpp
  test_worlds.cpp
  test_contacts.cpp)
target_include_directories(test_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_sim PRIVATE clickgo::sim GTest::gtest_main clickgo_warnings)
target_compile_definitions(test_sim PRIVATE CLICKGO_RESOURCE_DIR="${CLICKGO_RESOURCE_DIR}")
gtest_discover_tests(test_sim DISCOVERY_TIMEOUT 60)
