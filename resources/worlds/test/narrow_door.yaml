# A door only 0.7 m wide (the robot is 0.40 m wide): 2.5 m through it to the mark.
name: narrow_door
bounds_m: [-1.5, 4.5, -2.5, 2.5]
obstacles:
  - {type: wall, from_m: [1.2, -2.5], to_m: [1.2, -0.35], thickness_m: 0.12, height_m: 2.0}
  - {type: wall, from_m: [1.2, 0.35], to_m: [1.2, 2.5], thickness_m: 0.12, height_m: 2.0}
floor_marks:
  - {center_m: [2.5, 0.0], size_m: [1.0, 0.6], yaw_deg: 0, color_rgb: [220, 30, 30]}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
goal: {x_m: 2.5, y_m: 0.0, yaw_deg: 0}
timeout_s: 60
