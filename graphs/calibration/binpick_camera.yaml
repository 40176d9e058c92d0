%YAML:1.0
---
camera_name: binpick_eye_in_hand
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.3660223984037755e+03, 0., 3.1998106044347486e+02, 0.,
       1.3662206443509713e+03, 2.3858478662040909e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -1.0210597953304047e-02, 3.8680000775246171e-01,
       -5.1087142313071504e-05, 1.0200818865862342e-04,
       5.6271111462093499e-03 ]
rms: 6.9375437114667898e-02
board: "chessboard 8x5, 0.01 m"
views: 30
calibration_time: "2026-12-16T14:36:59Z"
