# Any ROS 2 differential-drive base (a Create 3, ...) for motion and odometry; an RPLidar and
# a USB camera plugged into the agent's own computer.
base: {type: ros2, cmd_vel: cmd_vel, odom: odom}
lidar: {type: rplidar, port: /dev/ttyUSB0, baud: 115200}
camera: {type: opencv, source: /dev/video0, width: 640, height: 480, fps: 30}
joints: {type: fixed}
ros2: {domain: 0, namespace: ""}
