# Helpers shared by the test tiers: child processes and their /dev/shm files (agent, console,
# transport peer), scratch directories (core, tools).
add_library(clickgo_test_process STATIC process_util.hpp process_util.cpp temp_dir.hpp
  temp_dir.cpp)
target_include_directories(clickgo_test_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(clickgo_test_process PRIVATE clickgo_warnings)

# The network tests' harness: namespaces with NAT, delay, loss and bandwidth caps
# (impaired_network.hpp), and the NFQUEUE delayer it runs in the routers (the kernel has no
# netem). Both only where libnetfilter_queue is installed.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(NETFILTER_QUEUE IMPORTED_TARGET libnetfilter_queue)
endif()
if(NETFILTER_QUEUE_FOUND)
  add_executable(clickgo-test-netdelay net/netdelay.cpp)
  target_link_libraries(clickgo-test-netdelay PRIVATE PkgConfig::NETFILTER_QUEUE clickgo_warnings)

  add_library(clickgo_test_net STATIC impaired_network.hpp impaired_network.cpp netns_util.hpp
    netns_util.cpp)
  target_include_directories(clickgo_test_net PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(clickgo_test_net PUBLIC clickgo_test_process PRIVATE clickgo_warnings)
  target_compile_definitions(clickgo_test_net PRIVATE
    CLICKGO_TEST_NETDELAY_BIN="$<TARGET_FILE:clickgo-test-netdelay>")
  add_dependencies(clickgo_test_net clickgo-test-netdelay)
endif()
