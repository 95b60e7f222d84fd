# bench_transport: heartbeat round trip and video latency/rate between two processes.
add_executable(bench_transport bench_transport.cpp)
target_link_libraries(bench_transport PRIVATE clickgo::transport benchmark::benchmark
  clickgo_warnings)
