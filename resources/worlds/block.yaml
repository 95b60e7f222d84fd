# Paper experiment 3: 2 m, bypassing a 1 x 1 m block that stands on the straight line.
# The block is 0.35 m high: tall enough for the lidar (0.25 m above the floor) and low
# enough that the Webot's camera (1.25 m up, 20 deg down) sees the goal mark over it, so the
# operator can click the goal from the start.
name: block
bounds_m: [-1.5, 4.5, -2.5, 2.5]
obstacles:
  - {type: box, center_m: [0.9, 0.0], size_m: [1.0, 1.0], yaw_deg: 0, height_m: 0.35}
floor_marks:
  - {center_m: [2.0, 0.0], size_m: [1.0, 0.6], yaw_deg: 0, color_rgb: [220, 30, 30]}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
goal: {x_m: 2.0, y_m: 0.0, yaw_deg: 0}
timeout_s: 60
