# Transport tests: real Fast DDS participants on private domains 100..149, loopback only.
add_executable(transport_peer transport_peer.cpp)
target_link_libraries(transport_peer PRIVATE clickgo::transport clickgo_warnings)

add_executable(test_transport
  test_exchange.cpp
  test_heartbeat.cpp
  test_link_meter.cpp
  test_qos.cpp
  test_node.cpp
  test_process.cpp
  test_security.cpp
  # Last: NodeOptions.DomainOutsideZeroTo232IsRefused needs domain 232, whose ports Fast DDS
  # only computes for the first 63 participants of a process (the link tests make ~60).
  test_link.cpp
  test_link_discovery.cpp
  test_link_loss.cpp
  test_link_profile.cpp)
target_link_libraries(test_transport PRIVATE clickgo::transport clickgo_test_process GTest::gtest_main
  clickgo_warnings)
target_compile_definitions(test_transport PRIVATE
  CLICKGO_TRANSPORT_PEER="$<TARGET_FILE:transport_peer>"
  CLICKGO_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
add_dependencies(test_transport transport_peer)
gtest_discover_tests(test_transport
  PROPERTIES ENVIRONMENT "SKIP_DEFAULT_XML=1" LABELS transport TIMEOUT 60
  DISCOVERY_TIMEOUT 30)
