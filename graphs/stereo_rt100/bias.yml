%YAML:1.0
---
format: graspflow-stereo-bias
version: 1
# estimate - truth = coefficients * [1, x, y]^T per axis (rows x, y, z), x and y of the estimate, m
frame: rt100_base
samples: 36
coefficients: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 6.0842341639550900e-03, -2.7836541144612953e-02,
       -2.3578733780657592e-02, 1.0566829682120653e-02,
       -3.7492028064990392e-02, 2.6704459505416195e-02,
       1.6679734666098134e-03, -7.5112886690339564e-04,
       5.6777603412553231e-03 ]
