# Console tests: pure helpers, the view-model and real Qt widgets on the offscreen platform.
if(NOT TARGET clickgo_console_lib)
  return()  # -DCLICKGO_BUILD_CONSOLE=OFF
endif()
find_package(Qt5 5.15 REQUIRED COMPONENTS Test)
add_executable(test_console
  console_test_util.hpp
  test_main.cpp
  test_frame_geometry.cpp
  test_drive_input.cpp
  test_status_text.cpp
  test_view_model.cpp
  test_control.cpp
  test_bridge_trust.cpp
  test_bridge_relink.cpp
  test_video_pipeline.cpp
  test_widgets.cpp)
target_link_libraries(test_console PRIVATE clickgo_console_lib Qt5::Test GTest::gtest
  clickgo_warnings)
target_compile_definitions(test_console PRIVATE
  CLICKGO_TEST_RESOURCE_DIR="${CLICKGO_RESOURCE_DIR}"
  CLICKGO_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
gtest_discover_tests(test_console
  PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" LABELS console
  DISCOVERY_TIMEOUT 60)

# The real clickgo-console binary: SIGTERM / SIGINT end it cleanly.
add_executable(test_console_process test_console_process.cpp)
target_link_libraries(test_console_process PRIVATE clickgo_test_process GTest::gtest_main
  clickgo_warnings)
target_compile_definitions(test_console_process PRIVATE
  CLICKGO_CONSOLE_BIN="$<TARGET_FILE:clickgo-console>")
add_dependencies(test_console_process clickgo-console)
gtest_discover_tests(test_console_process PROPERTIES LABELS console TIMEOUT 60
  DISCOVERY_TIMEOUT 60)
