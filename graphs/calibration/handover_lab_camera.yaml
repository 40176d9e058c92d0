%YAML:1.0
---
camera_name: handover_lab
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 6.5966724683000405e+02, 0., 3.1956521065933606e+02, 0.,
       6.5965513040801090e+02, 2.3909960850960420e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -2.8884938691044088e-01, 8.7539514194870049e-02,
       1.1977136363956673e-03, -1.7408942317245237e-04,
       2.2288836878823635e-02 ]
rms: 6.7526068798569178e-02
board: "chessboard 8x5, 0.04 m"
views: 30
calibration_time: "2026-12-18T14:03:13Z"
