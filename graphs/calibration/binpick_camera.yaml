%YAML:1.0
---
camera_name: binpick_eye_in_hand
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.3657907635983979e+03, 0., 3.2291957638211744e+02, 0.,
       1.3658999022506071e+03, 2.3919408845498126e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -3.4192238007314010e-02, -7.7566924614969079e-01,
       4.8334462693605946e-04, 4.0282532326885072e-03,
       -3.9217678759224821e-02 ]
rms: 6.9204443971279145e-02
board: "chessboard 8x5, 0.01 m"
views: 30
calibration_time: "2026-12-18T10:45:38Z"
