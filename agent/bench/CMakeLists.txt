# clickgo-bench (SPEC §2): trial runner library (tests link it) and a thin main.
add_library(clickgo_bench_lib STATIC src/runner.cpp src/paper.cpp)
target_include_directories(clickgo_bench_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clickgo_bench_lib
  PUBLIC clickgo::cycle clickgo::nav clickgo::sim nlohmann_json::nlohmann_json
  PRIVATE clickgo_warnings)

add_executable(clickgo-bench src/main.cpp)
target_compile_definitions(clickgo-bench PRIVATE CLICKGO_RESOURCES="${CLICKGO_RESOURCE_DIR}")
target_link_libraries(clickgo-bench PRIVATE clickgo_bench_lib CLI11::CLI11 spdlog::spdlog
  clickgo_warnings)
