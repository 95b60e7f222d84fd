# Safety: velocity governor, watchdogs, link monitor and the arbitration rules (pure C++).
add_library(clickgo_safety STATIC
  src/velocity_governor.cpp
  src/monitors.cpp
  src/supervisor.cpp)
add_library(clickgo::safety ALIAS clickgo_safety)
target_include_directories(clickgo_safety PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clickgo_safety PUBLIC clickgo::core clickgo::driver
  PRIVATE clickgo_warnings)
