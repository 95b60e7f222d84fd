# Helpers shared by the test tiers: child processes and their /dev/shm files (agent, console,
# transport peer), scratch directories (core, tools).
add_library(clickgo_test_process STATIC process_util.hpp process_util.cpp temp_dir.hpp
  temp_dir.cpp)
target_include_directories(clickgo_test_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(clickgo_test_process PRIVATE clickgo_warnings)
