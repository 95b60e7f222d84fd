# bench_projection: ClickGo pixel -> floor against OpenCV undistortion + the same ray-plane step.
add_executable(bench_projection bench_projection.cpp)
target_link_libraries(bench_projection PRIVATE clickgo::core ${OpenCV_LIBS} benchmark::benchmark
  clickgo_warnings)
target_compile_definitions(bench_projection PRIVATE
  CLICKGO_ROBOTS_DIR="${CLICKGO_RESOURCE_DIR}/robots")
