%YAML:1.0
---
format: graspflow-stereo-bias
version: 1
# estimate - truth = coefficients * [1, x, y]^T per axis (rows x, y, z), x and y of the estimate, m
frame: rt100_base
samples: 37
coefficients: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 2.9478822029134196e-04, -9.3900394173117314e-03,
       -2.6882816559536747e-02, 1.2130749186696080e-02,
       -4.5612430598219608e-02, 1.7763297002058764e-02,
       1.4973205810171709e-03, -4.7237046298102689e-04,
       4.7217801256762230e-03 ]
