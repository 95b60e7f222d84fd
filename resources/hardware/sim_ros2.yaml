# The simulator served as a ROS 2 robot (clickgo-ros2-robot): everything on ROS 2 topics.
base: {type: ros2, cmd_vel: cmd_vel, odom: odom}
lidar: {type: ros2, topic: scan}
camera: {type: ros2, topic: image_raw/compressed}
joints: {type: fixed}
ros2: {domain: 0, namespace: ""}
