# Headless tools of the shared layer. clickgo-project: pixel <-> floor from the command line.
add_library(clickgo_project_lib STATIC project/project_cli.cpp project/batch.cpp)
target_include_directories(clickgo_project_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/project>)
target_link_libraries(clickgo_project_lib
  PUBLIC clickgo::core
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json clickgo_warnings)

add_executable(clickgo-project project/main.cpp)
target_link_libraries(clickgo-project PRIVATE clickgo_project_lib clickgo_warnings)

# clickgo-calibrate: camera calibration from checkerboard pictures -> camera_info YAML.
add_subdirectory(calibrate)

# clickgo-relay: the reachable host a robot and its consoles, both behind NAT, dial out to.
add_library(clickgo_relay_lib STATIC relay/relay.cpp)
target_include_directories(clickgo_relay_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/relay>)
target_link_libraries(clickgo_relay_lib PUBLIC clickgo::transport PRIVATE clickgo_warnings)

add_executable(clickgo-relay relay/main.cpp)
target_link_libraries(clickgo-relay PRIVATE clickgo_relay_lib clickgo::core CLI11::CLI11
  nlohmann_json::nlohmann_json clickgo_warnings)
