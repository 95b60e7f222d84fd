# clickgo-calibrate tests: synthetic checkerboard pictures through known cameras (the presets'
# calibrations), the real binary run on them, its file read back with the core's loader.
if(TARGET clickgo-calibrate)
  add_executable(test_calibrate
    board_render.cpp
    calibrate_test_util.cpp
    test_detect.cpp
    test_calibrate.cpp
    test_calibrate_cli.cpp
    test_calibration_checks.cpp)
  target_include_directories(test_calibrate PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_calibrate PRIVATE clickgo_calibrate_lib clickgo::core clickgo_test_process ${OpenCV_LIBS}
    nlohmann_json::nlohmann_json GTest::gtest_main clickgo_warnings)
  target_compile_definitions(test_calibrate PRIVATE
    CLICKGO_ROBOTS_DIR="${CLICKGO_RESOURCE_DIR}/robots"
    CLICKGO_CALIBRATE_BIN="$<TARGET_FILE:clickgo-calibrate>")
  add_dependencies(test_calibrate clickgo-calibrate)
  gtest_discover_tests(test_calibrate DISCOVERY_TIMEOUT 60)
endif()
