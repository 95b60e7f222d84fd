# A wall 1.6 m ahead. The "goal" is a floor point behind it: its pixel shows the wall, so a
# click there must be refused as on_obstacle and the robot must not move.
name: wall_click
bounds_m: [-1.5, 4.5, -2.5, 2.5]
obstacles:
  - {type: wall, from_m: [1.6, -2.5], to_m: [1.6, 2.5], thickness_m: 0.1, height_m: 2.0}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
goal: {x_m: 2.6, y_m: 0.0, yaw_deg: 0}
timeout_s: 20
