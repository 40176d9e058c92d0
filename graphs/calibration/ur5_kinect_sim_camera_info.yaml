# The simulated Kinect v2 of the ur5_kinect cell (plugins/sim/scenes/ur5_kinect.xml, camera
# `kinect`, fovy 44.314 deg, 640x480) as ROS camera_info: fx = fy = 240 / tan(fovy / 2),
# principal point at the image centre ((640 - 1) / 2, (480 - 1) / 2), no distortion - the model
# the sim camera gives its images when it has no `calibration`. graphs/ur5_kinect_record.yaml's
# folders take it as their camera_info.yaml (plugins/eval/tests checks it against the sim camera).
image_width: 640
image_height: 480
camera_name: kinect
camera_matrix:
  rows: 3
  cols: 3
  data: [589.36602366189, 0, 319.5, 0, 589.36602366189, 239.5, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0, 0, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [589.36602366189, 0, 319.5, 0, 0, 589.36602366189, 239.5, 0, 0, 0, 1, 0]
