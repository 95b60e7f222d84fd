# Webot-like telepresence robot (Wicron Webot, paper "Semi-automatic control of telepresence
# robots"). The real Webot's dimensions are not published; these are plausible values.
# Every key below is required (docs/CONTRACT.md §Robot file: a file with a missing key is
# refused); only a chain row's `joint` is optional (a row without it is fixed). See
# resources/robots/README.md.
robot:
  name: webot
  footprint_m: [[0.22, 0.20], [-0.22, 0.20], [-0.22, -0.20], [0.22, -0.20]]  # base frame, CCW
  max_speed_mps: 0.4
  max_turn_rate_dps: 90
  max_accel_mps2: 0.5
camera:
  calibration: webot_camera.yaml      # camera_info YAML, relative to this file
  chain:                              # base -> last link, in order
    - {theta_deg: 0, d_m: 1.05, a_m: 0.06, alpha_deg: 0}                  # mast (fixed)
    - {joint: pan,  theta_deg: 0,   d_m: 0.20, a_m: 0.00, alpha_deg: -90} # pan about base z
    - {joint: tilt, theta_deg: -90, d_m: 0.00, a_m: 0.03, alpha_deg: 0}   # tilt; + looks down
  optical_axes: ["-z", "-x", "+y"]    # paper eq. 10
  joints_deg: {pan: 0, tilt: 20}      # looks forward, 20 deg down
  joint_limits_deg: {pan: [-90, 90], tilt: [-10, 60]}
projection:
  max_range_m: 6.0                    # clicks farther than this are refused
lidar:
  pose: {x_m: 0.15, y_m: 0.0, z_m: 0.25, yaw_deg: 0}
  range_max_m: 6.0
  beams: 360
