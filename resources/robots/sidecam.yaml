# Camera on an arm at the front left, pan and tilt joints, mounted rolled by 90 degrees (the
# image's x axis points down in the world). Test preset for unusual optical axes.
robot:
  name: sidecam
  footprint_m: [[0.30, 0.25], [-0.30, 0.25], [-0.30, -0.25], [0.30, -0.25]]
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
