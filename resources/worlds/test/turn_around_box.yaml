# The goal lies right behind a long, low box (2.6 m across the path, 0.3 m high: the lidar
# at 0.25 m sees it, the camera sees the mark over it). The robot must leave the straight
# line, go round the box's end and turn back in behind it.
name: turn_around_box
bounds_m: [-1.5, 4.5, -3.0, 3.0]
obstacles:
  - {type: box, center_m: [1.2, -0.2], size_m: [0.5, 2.6], yaw_deg: 0, height_m: 0.3}
floor_marks:
  - {center_m: [2.3, 0.0], size_m: [1.0, 0.6], yaw_deg: 0, color_rgb: [220, 30, 30]}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
goal: {x_m: 2.3, y_m: 0.0, yaw_deg: 0}
timeout_s: 90
