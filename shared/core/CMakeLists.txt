# clickgo::core — the geometry core and configuration (pure C++: Eigen, yaml-cpp; no Qt/DDS).
configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
add_library(clickgo_core STATIC
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  src/types.cpp
  src/camera_model.cpp
  src/kinematics.cpp
  src/camera_rig.cpp
  src/projection.cpp
  src/goal_check.cpp
  src/states.cpp
  src/hardware_config.cpp
  src/config_file.cpp
  src/user_cache.cpp
  src/yaml_reader.cpp
  src/robot_config.cpp
  src/resources.cpp)
add_library(clickgo::core ALIAS clickgo_core)
target_include_directories(clickgo_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clickgo_core
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp clickgo_warnings)
# Resources relative to the programs' directory (no absolute path in any binary).
target_compile_definitions(clickgo_core PRIVATE
  CLICKGO_RESOURCE_RELDIR="${CLICKGO_RESOURCE_RELDIR}")
