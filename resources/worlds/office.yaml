# A cluttered office: desks (boxes), chairs and a plant (cylinders), a cabinet, a partition
# wall and a person pacing across the room just beyond the goal. The goal is 4.5 m away,
# past the clutter.
name: office
bounds_m: [-1.0, 6.5, -3.0, 3.0]
obstacles:
  - {type: box, center_m: [1.6, 1.9], size_m: [1.4, 0.7], yaw_deg: 0, height_m: 0.75}    # desk
  - {type: box, center_m: [1.6, -1.9], size_m: [1.4, 0.7], yaw_deg: 0, height_m: 0.75}   # desk
  - {type: box, center_m: [3.6, 2.1], size_m: [1.2, 0.6], yaw_deg: 10, height_m: 0.75}   # desk
  - {type: box, center_m: [5.9, -2.2], size_m: [0.5, 1.0], yaw_deg: 0, height_m: 1.8}    # cabinet
  - {type: cylinder, center_m: [1.5, 1.2], radius_m: 0.25, height_m: 0.9}                # chair
  - {type: cylinder, center_m: [1.9, -1.1], radius_m: 0.25, height_m: 0.9}               # chair
  - {type: cylinder, center_m: [3.4, 1.35], radius_m: 0.25, height_m: 0.9}               # chair
  - {type: cylinder, center_m: [2.7, -0.55], radius_m: 0.22, height_m: 0.9}              # stray chair
  - {type: cylinder, center_m: [4.7, 2.5], radius_m: 0.2, height_m: 1.2}                 # plant
  - {type: wall, from_m: [3.2, -3.0], to_m: [3.2, -1.3], thickness_m: 0.08, height_m: 1.6}  # partition
movers:
  - {radius_m: 0.25, height_m: 1.7, speed_mps: 0.5, path_m: [[5.25, -1.4], [5.25, 2.6]]}  # person
floor_marks:
  - {center_m: [4.5, 0.0], size_m: [1.0, 0.6], yaw_deg: 0, color_rgb: [220, 30, 30]}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
goal: {x_m: 4.5, y_m: 0.0, yaw_deg: 0}
timeout_s: 90
