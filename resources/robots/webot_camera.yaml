# ROS camera_info of the Webot's head camera: 640x480, about 62 deg horizontal field of view,
# mild barrel distortion as a typical webcam lens calibrates to.
image_width: 640
image_height: 480
camera_name: webot_head
camera_matrix:
  rows: 3
  cols: 3
  data: [532.5, 0.0, 321.8, 0.0, 531.9, 238.6, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.118, 0.071, 0.0006, -0.0004, -0.012]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [520.1, 0.0, 321.2, 0.0, 0.0, 524.3, 238.1, 0.0, 0.0, 0.0, 1.0, 0.0]
