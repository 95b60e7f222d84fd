# Tall robot with a narrow lens (pincushion k1 = +0.4) looking steeply down, three-joint head.
# Test preset: positive radial distortion, a yaw offset and a roll joint in the chain.
robot:
  name: telecam
  footprint_m: [[0.25, -0.25], [0.25, 0.25], [-0.25, 0.25], [-0.25, -0.25]]  # written CW
  max_speed_mps: 0.3
  max_turn_rate_dps: 45
  max_accel_mps2: 0.3
camera:
  calibration: telecam_camera.yaml
  chain:
    - {theta_deg: 0, d_m: 1.50, a_m: 0.0, alpha_deg: 0}
    - {joint: yaw, theta_deg: 0, d_m: 0.0, a_m: 0.12, alpha_deg: -90}
    - {joint: pitch, theta_deg: -90, d_m: 0.0, a_m: 0.0, alpha_deg: 90}
    - {joint: roll, theta_deg: 0, d_m: 0.08, a_m: 0.0, alpha_deg: 0}
  optical_axes: ["-y", "-x", "-z"]
  joints_deg: {yaw: 0, pitch: 45, roll: 0}
  joint_limits_deg: {yaw: [-170, 170], pitch: [0, 80], roll: [-30, 30]}
projection:
  max_range_m: 4.0
lidar:
  pose: {x_m: 0.0, y_m: 0.0, z_m: 0.35, yaw_deg: 180}
  range_max_m: 10.0
  beams: 1080
