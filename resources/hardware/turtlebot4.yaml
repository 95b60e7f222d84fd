# TurtleBot 4: a Create 3 base, its RPLidar A1 and OAK-D camera, all on ROS 2 topics (the
# robot's own ROS 2 runs them; the agent joins its DDS domain, no ROS on the agent's side).
# Use with a robot file measured on your robot (see docs/HARDWARE.md).
base: {type: ros2, cmd_vel: cmd_vel, odom: odom}
lidar: {type: ros2, topic: scan}
camera: {type: ros2, topic: oakd/rgb/preview/image_raw}
joints: {type: fixed}
ros2: {domain: 0, namespace: ""}
