# 800x600 narrow camera with strong pincushion distortion (k1 = +0.4).
image_width: 800
image_height: 600
camera_name: telecam
camera_matrix:
  rows: 3
  cols: 3
  data: [1100.0, 0.0, 401.5, 0.0, 1098.0, 297.2, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.4, 0.1, -0.0012, 0.0009, 0.05]
