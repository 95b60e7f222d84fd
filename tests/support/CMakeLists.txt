# Helpers shared by the tests that run real programs (agent, console, transport peer).
add_library(clickgo_test_process STATIC process_util.hpp process_util.cpp)
target_include_directories(clickgo_test_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(clickgo_test_process PRIVATE clickgo_warnings)
