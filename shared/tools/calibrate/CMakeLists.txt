# clickgo-calibrate: checkerboard calibration -> camera_info YAML. Logic in clickgo_calibrate_lib
# (linked by tests/tools), main.cpp is a thin wrapper.
add_library(clickgo_calibrate_lib STATIC calibration.cpp calibrate_cli.cpp)
target_include_directories(clickgo_calibrate_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(clickgo_calibrate_lib
  PUBLIC clickgo::core ${OpenCV_LIBS}
  PRIVATE yaml-cpp CLI11::CLI11 nlohmann_json::nlohmann_json clickgo_warnings)

add_executable(clickgo-calibrate main.cpp)
target_link_libraries(clickgo-calibrate PRIVATE clickgo_calibrate_lib clickgo_warnings)
