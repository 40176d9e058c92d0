%YAML:1.0
---
camera_name: kinect
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.8947133980744729e+02, 0., 3.1923005288771043e+02, 0.,
       5.8947607462234441e+02, 2.3950386615977732e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -4.6473172540459736e-04, 4.3769322559718696e-03,
       2.7945171547161080e-05, -1.0997377512323590e-04,
       -4.9874210497622843e-03 ]
rms: 6.0594101715445728e-02
board: "chessboard 8x5, 0.025 m"
views: 30
calibration_time: "2026-12-16T14:38:45Z"
