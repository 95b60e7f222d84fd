# A person walks across the robot's straight path (0.5 m/s, from the right to the left and
# back) while it drives 3 m to the mark.
name: person_crossing
bounds_m: [-1.5, 5.0, -3.0, 3.0]
movers:
  - {radius_m: 0.25, height_m: 1.7, speed_mps: 0.5, path_m: [[1.8, -2.7], [1.8, 2.7]]}
floor_marks:
  - {center_m: [3.0, 0.0], size_m: [1.0, 0.6], yaw_deg: 0, color_rgb: [220, 30, 30]}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
goal: {x_m: 3.0, y_m: 0.0, yaw_deg: 0}
timeout_s: 60
