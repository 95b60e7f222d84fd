# clickgo::ros2 — the robot streams (BaseDriver, LidarSource, CameraSource, JointsDriver)
# over ROS 2 topics with plain Fast DDS, and the simulator served as a ROS 2 robot
# (Ros2SimRobot, clickgo-ros2-robot). Fast DDS and the generated ROS 2 types stay PRIVATE.
add_library(clickgo_ros2 STATIC
  src/participant.cpp
  src/convert.cpp
  src/base.cpp
  src/lidar.cpp
  src/camera.cpp
  src/joints.cpp)
add_library(clickgo::ros2 ALIAS clickgo_ros2)
target_include_directories(clickgo_ros2
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(clickgo_ros2
  PUBLIC clickgo::core clickgo::driver
  PRIVATE clickgo_ros2_idl clickgo::fastdds opencv_imgcodecs opencv_imgproc spdlog::spdlog Threads::Threads
          clickgo_warnings)

# The simulator as a ROS 2 robot: its own library, so a real robot's agent does not link
# the simulator through clickgo::ros2. clickgo::sim is public: the options take a sim::World
# and sim::SimOptions, and the bench reads the ground truth from the sim::Simulator.
add_library(clickgo_ros2_sim STATIC src/sim_robot.cpp)
add_library(clickgo::ros2_sim ALIAS clickgo_ros2_sim)
target_include_directories(clickgo_ros2_sim
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(clickgo_ros2_sim
  PUBLIC clickgo::ros2 clickgo::core clickgo::sim
  PRIVATE clickgo_ros2_idl opencv_imgcodecs spdlog::spdlog Threads::Threads
          clickgo_warnings)

add_executable(clickgo-ros2-robot tools/ros2_robot_main.cpp)
target_link_libraries(clickgo-ros2-robot PRIVATE clickgo::ros2_sim CLI11::CLI11 clickgo_warnings)
