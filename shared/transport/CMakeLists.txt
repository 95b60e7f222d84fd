# clickgo::transport — typed publish/subscribe over Fast DDS (docs/CONTRACT.md §DDS topics and
# QoS). Fast DDS and the generated types stay PRIVATE: the public headers only need
# clickgo::core.
add_library(clickgo_transport STATIC
  src/convert.cpp
  src/heartbeat.cpp
  src/link_meter.cpp
  src/link_profile.cpp
  src/log.cpp
  src/node.cpp
  src/qos.cpp
  src/shutdown.cpp
  src/wan_qos.cpp)
add_library(clickgo::transport ALIAS clickgo_transport)
target_include_directories(clickgo_transport
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(clickgo_transport
  PUBLIC clickgo::core
  PRIVATE clickgo_idl clickgo::fastdds spdlog::spdlog yaml-cpp Threads::Threads clickgo_warnings)

# clickgo::fastdds — what every Fast DDS user of a process needs once (the transport here,
# the ROS 2 drivers of agent/ros2): its public header has no Fast DDS header.
add_library(clickgo_fastdds STATIC fastdds/src/process.cpp)
add_library(clickgo::fastdds ALIAS clickgo_fastdds)
target_include_directories(clickgo_fastdds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/fastdds/include>)
target_link_libraries(clickgo_fastdds PRIVATE fastrtps clickgo_warnings)
