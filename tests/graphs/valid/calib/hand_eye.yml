%YAML:1.0
---
# tool0_T_camera: the camera 5 cm along the tool's z axis, turned 90 degrees about it.
T: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 0., -1., 0., 0., 1., 0., 0., 0., 0., 0., 1., 0.05, 0., 0., 0., 1. ]
