# Paper experiment 3: 2 m, bypassing a 1 x 1 m block that stands in the robot's straight
# path. The block is centred 0.58 m to the left of the line: its edge (y = 0.08 m) sits well
# inside the 0.40 m-wide swept footprint of a straight drive, so the robot must go round it,
# while the lidar beam and the camera's line of sight toward the goal pass beside it — the
# goal mark stays visible and clicking it is not refused as on_obstacle (a block right on
# the line would put a lidar return before the goal point on the beam toward it).
# 0.45 m high: well above the lidar's scan plane (0.25 m).
name: block
bounds_m: [-1.5, 4.5, -2.5, 2.5]
obstacles:
  - {type: box, center_m: [0.9, 0.58], size_m: [1.0, 1.0], yaw_deg: 0, height_m: 0.45}
floor_marks:
  - {center_m: [2.0, 0.0], size_m: [1.0, 0.6], yaw_deg: 0, color_rgb: [220, 30, 30]}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
goal: {x_m: 2.0, y_m: 0.0, yaw_deg: 0}
timeout_s: 60
