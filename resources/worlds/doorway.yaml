# Paper experiment 2: 2 m through a doorway about 0.8 m wide (in a wall across the room at
# x = 1 m) to the 1 x 0.6 m marked area beyond it.
name: doorway
bounds_m: [-1.5, 4.5, -2.5, 2.5]
obstacles:
  - {type: wall, from_m: [1.0, -2.5], to_m: [1.0, -0.4], thickness_m: 0.1, height_m: 2.0}
  - {type: wall, from_m: [1.0, 0.4], to_m: [1.0, 2.5], thickness_m: 0.1, height_m: 2.0}
floor_marks:
  - {center_m: [2.0, 0.0], size_m: [1.0, 0.6], yaw_deg: 0, color_rgb: [220, 30, 30]}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
goal: {x_m: 2.0, y_m: 0.0, yaw_deg: 0}
timeout_s: 60
