image_width: 640
image_height: 480
camera_name: binpick_eye_in_hand
camera_matrix:
  rows: 3
  cols: 3
  data: [1365.7907636, 0, 322.919576382, 0, 1365.89990225, 239.194088455, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.0341922380073, -0.77566924615, 0.000483344626936, 0.00402825323269, -0.0392176787592]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [1365.7907636, 0, 322.919576382, 0, 0, 1365.89990225, 239.194088455, 0, 0, 0, 1, 0]
