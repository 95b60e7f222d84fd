# Camera on an arm at the front left, pan and tilt joints, mounted rolled by 90 degrees (the
# image's x axis points down in the world). Test preset for unusual optical axes.
robot:
  name: sidecam
  footprint_m: [[0.30, 0.25], [-0.30, 0.25], [-0.30, -0.25], [0.30, -0.25]]
  max_speed_mps: 0.5
  max_turn_rate_dps: 60
  max_accel_mps2: 0.4
camera:
  calibration: sidecam_camera.yaml
  chain:
    - {theta_deg: 45, d_m: 0.70, a_m: 0.10, alpha_deg: 0}                # mast and arm
    - {joint: pan, theta_deg: -45, d_m: 0.15, a_m: 0.0, alpha_deg: 90}  # pan about base z
    - {joint: tilt, theta_deg: 0, d_m: 0.02, a_m: 0.06, alpha_deg: 0}   # - looks down
  optical_axes: ["-y", "-z", "+x"]
  joints_deg: {pan: 10, tilt: -25}
  joint_limits_deg: {pan: [-60, 60], tilt: [-70, 10]}
projection:
  max_range_m: 5.0
lidar:
  pose: {x_m: 0.20, y_m: -0.05, z_m: 0.20, yaw_deg: 5}
  range_max_m: 8.0
  beams: 360
