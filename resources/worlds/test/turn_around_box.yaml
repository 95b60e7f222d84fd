# A tall box in front-left of the robot; the goal lies beyond its far corner, to the left,
# with a final heading of 90 deg. The beam and the line of sight toward the goal pass 7 cm
# beside the box's corner, so the goal is visible and clickable, but a straight drive would
# clip the box: the robot must turn left around it, then turn to face +y at the goal.
name: turn_around_box
bounds_m: [-1.5, 4.5, -2.5, 3.0]
obstacles:
  - {type: box, center_m: [1.3, 0.05], size_m: [0.6, 0.5], yaw_deg: 0, height_m: 0.8}
floor_marks:
  - {center_m: [2.2, 0.9], size_m: [1.0, 0.6], yaw_deg: 90, color_rgb: [220, 30, 30]}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
goal: {x_m: 2.2, y_m: 0.9, yaw_deg: 90}
timeout_s: 90
