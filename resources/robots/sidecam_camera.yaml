# 640x480 camera with strong barrel distortion and visible tangential terms.
image_width: 640
image_height: 480
camera_name: sidecam
camera_matrix:
  rows: 3
  cols: 3
  data: [455.0, 0.0, 318.2, 0.0, 457.5, 243.7, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.34, 0.13, 0.0021, -0.0017, -0.021]
