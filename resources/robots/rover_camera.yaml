# 1280x720 wide-angle camera with strong barrel distortion (k1 = -0.35).
image_width: 1280
image_height: 720
camera_name: rover_wide
camera_matrix:
  rows: 3
  cols: 3
  data: [902.4, 0.0, 642.3, 0.0, 899.7, 358.9, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.35, 0.14, 0.0008, -0.0005, -0.025]
