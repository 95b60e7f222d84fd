# clickgo::cycle — the one control cycle (driver -> navigation and safety -> driver) that the
# agent service, clickgo-bench and the navigation tests all run.
add_library(clickgo_cycle STATIC src/control_cycle.cpp)
add_library(clickgo::cycle ALIAS clickgo_cycle)
target_include_directories(clickgo_cycle PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clickgo_cycle
  PUBLIC clickgo::core clickgo::driver clickgo::nav clickgo::safety
  PRIVATE clickgo_warnings)
