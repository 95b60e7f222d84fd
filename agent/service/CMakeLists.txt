# clickgo::agent_service — the DDS node, threads and logging of clickgo-agent; the main is thin.
add_library(clickgo_agent_service STATIC
  src/agent_options.cpp
  src/agent_service.cpp
  src/agent_main.cpp
  src/config_check.cpp
  src/control_arbiter.cpp
  src/inbox.cpp
  src/refusal_log.cpp
  src/video_encoder.cpp
  src/video_adapter.cpp
  src/telemetry.cpp
  src/setup.cpp
  src/hardware_parts.cpp
  src/json_log.cpp
  src/validation.cpp)
add_library(clickgo::agent_service ALIAS clickgo_agent_service)
target_include_directories(clickgo_agent_service
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(clickgo_agent_service
  PUBLIC clickgo::core clickgo::transport clickgo::safety clickgo::hardware clickgo::cycle
  PRIVATE clickgo::sim clickgo::nav clickgo::ros2 clickgo::hw clickgo::video CLI11::CLI11 nlohmann_json::nlohmann_json
          spdlog::spdlog Threads::Threads ${OpenCV_LIBS} clickgo_warnings)

add_executable(clickgo-agent src/main.cpp)
target_link_libraries(clickgo-agent PRIVATE clickgo::agent_service clickgo_warnings)

# A minimal console-side client (no Qt) for the agent tests and clickgo-agent-probe.
add_library(clickgo_agent_client STATIC src/console_client.cpp)
add_library(clickgo::agent_client ALIAS clickgo_agent_client)
target_include_directories(clickgo_agent_client
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clickgo_agent_client PUBLIC clickgo::transport Threads::Threads
  PRIVATE clickgo_warnings)

# clickgo-agent-probe: the agent's figures (latency, CPU, memory, video), printed as JSON.
add_executable(clickgo-agent-probe tools/probe_main.cpp)
target_link_libraries(clickgo-agent-probe PRIVATE clickgo::agent_service clickgo::agent_client clickgo::sim
  clickgo::ros2_sim CLI11::CLI11 nlohmann_json::nlohmann_json clickgo_warnings)
target_include_directories(clickgo-agent-probe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
add_dependencies(clickgo-agent-probe clickgo-agent)
