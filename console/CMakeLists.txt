# Qt5 operator console: clickgo_console_lib (bridge, view-model, widgets) + thin clickgo-console.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets)
find_package(Qt5Gamepad 5.15 QUIET)

set(CLICKGO_CONSOLE_HEADERS
  include/clickgo/console/frame_geometry.hpp
  include/clickgo/console/drive_input.hpp
  include/clickgo/console/shown_frame.hpp
  include/clickgo/console/view_model.hpp
  include/clickgo/console/dds_bridge.hpp
  include/clickgo/console/video_view.hpp
  include/clickgo/console/mini_map.hpp
  include/clickgo/console/gamepad_input.hpp
  include/clickgo/console/main_window.hpp
  include/clickgo/console/console_app.hpp
  include/clickgo/console/status_text.hpp
  include/clickgo/console/robot_trust.hpp
  include/clickgo/console/video_pipeline.hpp)

add_library(clickgo_console_lib STATIC
  ${CLICKGO_CONSOLE_HEADERS}
  src/frame_geometry.cpp
  src/status_text.cpp
  src/robot_trust.cpp
  src/drive_input.cpp
  src/view_model.cpp
  src/view_model_overlays.cpp
  src/view_model_cursor.cpp
  src/dds_bridge.cpp
  src/video_pipeline.cpp
  src/video_view.cpp
  src/mini_map.cpp
  src/gamepad_input.cpp
  src/main_window.cpp
  src/console_app.cpp
  console.qrc)
set_target_properties(clickgo_console_lib PROPERTIES AUTOMOC ON AUTORCC ON)
target_include_directories(clickgo_console_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clickgo_console_lib
  PUBLIC Qt5::Widgets clickgo::core clickgo::transport clickgo::video
  PRIVATE clickgo_warnings CLI11::CLI11 spdlog::spdlog)
if(TARGET Qt5::Gamepad)
  target_link_libraries(clickgo_console_lib PRIVATE Qt5::Gamepad)
  target_compile_definitions(clickgo_console_lib PRIVATE CLICKGO_HAVE_QT_GAMEPAD=1)
else()
  message(STATUS "Qt5Gamepad not found: the console builds without gamepad support")
endif()

add_executable(clickgo-console src/main.cpp)
target_link_libraries(clickgo-console PRIVATE clickgo_console_lib clickgo_warnings)
