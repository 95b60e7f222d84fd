# Paper experiment 1 (section 4): 2 m over an open floor, stop in a 1 x 0.6 m marked area
# with the heading kept. Nothing but the room's walls, far away.
name: open_space
bounds_m: [-2.0, 5.0, -3.0, 3.0]
floor_marks:
  - {center_m: [2.0, 0.0], size_m: [1.0, 0.6], yaw_deg: 0, color_rgb: [220, 30, 30]}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
goal: {x_m: 2.0, y_m: 0.0, yaw_deg: 0}
timeout_s: 60
