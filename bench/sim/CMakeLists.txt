# Simulator figures: camera render per frame, lidar scan; and a snapshot tool that saves
# one rendered frame of a world as a PNG (docs/images/sim_<world>.png).
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE clickgo::sim benchmark::benchmark clickgo_warnings)
target_compile_definitions(bench_sim PRIVATE
  CLICKGO_RESOURCE_DIR="${CLICKGO_RESOURCE_DIR}")

add_executable(clickgo-sim-snapshot sim_snapshot.cpp)
target_link_libraries(clickgo-sim-snapshot PRIVATE clickgo::sim clickgo_warnings)
