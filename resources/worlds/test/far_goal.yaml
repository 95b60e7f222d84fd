# A goal 5 m away (the camera's reach is 6 m): far beyond one PTG's reach.
name: far_goal
bounds_m: [-1.5, 7.5, -3.0, 3.0]
obstacles:
  - {type: cylinder, center_m: [2.5, 1.2], radius_m: 0.25, height_m: 1.0}
  - {type: box, center_m: [3.5, -1.3], size_m: [0.8, 0.6], yaw_deg: 15, height_m: 0.75}
floor_marks:
  - {center_m: [5.0, 0.0], size_m: [1.0, 0.6], yaw_deg: 0, color_rgb: [220, 30, 30]}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
goal: {x_m: 5.0, y_m: 0.0, yaw_deg: 0}
timeout_s: 90
