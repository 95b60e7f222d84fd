# Navigation micro-benchmarks (figures, not pass/fail): ICP scan matching with 360 beams,
# goal-click evaluation.
add_executable(bench_nav bench_nav.cpp)
target_link_libraries(bench_nav PRIVATE clickgo::nav benchmark::benchmark clickgo_warnings)
