# The soak world (scripts/soak.sh): a 10 x 8 m hall with a few things to drive around and a
# person walking along one side, so that hours of random clicks keep the robot moving, meet
# obstacles now and then, and never end in a dead end.
name: soak_hall
bounds_m: [-5.0, 5.0, -4.0, 4.0]
obstacles:
  - {type: box, center_m: [2.2, 1.6], size_m: [1.2, 0.6], yaw_deg: 20, height_m: 0.75}   # table
  - {type: box, center_m: [-2.4, -1.8], size_m: [0.8, 0.8], yaw_deg: 0, height_m: 1.0}   # crate
  - {type: cylinder, center_m: [-1.8, 2.0], radius_m: 0.25, height_m: 0.9}               # chair
  - {type: cylinder, center_m: [1.5, -2.2], radius_m: 0.3, height_m: 1.2}                # plant
movers:
  - {radius_m: 0.25, height_m: 1.7, speed_mps: 0.4, path_m: [[-3.5, 2.6], [3.5, 2.6]]}   # person
floor_marks:
  - {center_m: [2.0, 0.0], size_m: [1.0, 0.6], yaw_deg: 0, color_rgb: [220, 30, 30]}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
goal: {x_m: 2.0, y_m: 0.0, yaw_deg: 0}
timeout_s: 60
