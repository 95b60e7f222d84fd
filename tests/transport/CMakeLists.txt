# Transport tests: real Fast DDS participants on private domains 100..149, loopback only.
add_executable(test_transport
  test_exchange.cpp
  test_qos.cpp
  test_node.cpp)
target_link_libraries(test_transport PRIVATE clickgo::transport GTest::gtest_main clickgo_warnings)
gtest_discover_tests(test_transport
  PROPERTIES ENVIRONMENT "SKIP_DEFAULT_XML=1" LABELS transport TIMEOUT 60
  DISCOVERY_TIMEOUT 30)
