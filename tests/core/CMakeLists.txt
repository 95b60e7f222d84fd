# Geometry core, configuration and clickgo-project tests (real OpenCV as the reference).
add_library(clickgo_core_test_support STATIC test_support.cpp)
target_include_directories(clickgo_core_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(clickgo_core_test_support
  PUBLIC clickgo::core clickgo_test_process ${OpenCV_LIBS} GTest::gtest
  PRIVATE clickgo_warnings)
target_compile_definitions(clickgo_core_test_support PUBLIC
  CLICKGO_ROBOTS_DIR="${CLICKGO_RESOURCE_DIR}/robots")

add_executable(test_core
  test_camera_model.cpp
  test_kinematics.cpp
  test_projection.cpp
  test_overlay.cpp
  test_goal_check.cpp
  test_config.cpp
  test_hardware_config.cpp
  test_presets.cpp
  test_independent.cpp
  test_config_file.cpp)
target_link_libraries(test_core PRIVATE clickgo_core_test_support GTest::gtest_main
  clickgo_warnings)
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60)

if(TARGET clickgo-project)
  add_executable(test_project_cli test_project_cli.cpp)
  target_link_libraries(test_project_cli PRIVATE clickgo_core_test_support
    nlohmann_json::nlohmann_json GTest::gtest_main clickgo_warnings)
  target_compile_definitions(test_project_cli PRIVATE
    CLICKGO_PROJECT_BIN="$<TARGET_FILE:clickgo-project>")
  add_dependencies(test_project_cli clickgo-project)
  gtest_discover_tests(test_project_cli DISCOVERY_TIMEOUT 60)
endif()
