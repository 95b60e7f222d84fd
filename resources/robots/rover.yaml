# Low rover with a wide-angle (about 86 deg) camera on a fixed bracket and one tilt joint.
# Test preset: other chain and optical axes than the Webot, strong barrel distortion.
robot:
  name: rover
  footprint_m: [[0.35, 0.0], [0.20, 0.28], [-0.30, 0.28], [-0.30, -0.28], [0.20, -0.28]]
  max_speed_mps: 0.8
  max_turn_rate_dps: 120
  max_accel_mps2: 1.0
camera:
  calibration: rover_camera.yaml
  chain:
    - {theta_deg: 0, d_m: 0.45, a_m: 0.20, alpha_deg: 90}                # bracket: z1 = -y
    - {joint: tilt, theta_deg: -30, d_m: 0.0, a_m: 0.05, alpha_deg: 0}   # + looks up
  optical_axes: ["+z", "-y", "+x"]
  joints_deg: {tilt: -5}              # 35 deg down
  joint_limits_deg: {tilt: [-40, 25]}
projection:
  max_range_m: 8.0
lidar:
  pose: {x_m: 0.25, y_m: 0.0, z_m: 0.30, yaw_deg: 0}
  range_max_m: 12.0
  beams: 720
