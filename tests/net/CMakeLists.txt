# Network tests: ImpairedNetwork (namespaces behind NAT, delay, loss, bandwidth caps) checked
# against what it claims. They need root (skipped otherwise), run alone (RUN_SERIAL: the
# figures are timings) and carry the label net: `ctest -L net`.
if(TARGET clickgo_test_net)
  add_executable(test_net
    net_probe.cpp
    test_topology.cpp
    test_impairments.cpp)
  target_include_directories(test_net PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_net PRIVATE clickgo_test_net GTest::gtest_main clickgo_warnings)
  gtest_discover_tests(test_net
    PROPERTIES LABELS net RUN_SERIAL TRUE TIMEOUT 60
    DISCOVERY_TIMEOUT 30)
endif()
