image_width: 640
image_height: 480
camera_name: binpick_eye_in_hand
camera_matrix:
  rows: 3
  cols: 3
  data: [1366.0223984, 0, 319.981060443, 0, 1366.22064435, 238.58478662, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.0102105979533, 0.386800007752, -5.10871423131e-05, 0.000102008188659, 0.00562711114621]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [1366.0223984, 0, 319.981060443, 0, 0, 1366.22064435, 238.58478662, 0, 0, 0, 1, 0]
