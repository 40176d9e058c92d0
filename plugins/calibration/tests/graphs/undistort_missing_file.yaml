# A calibration file that is not there: the loader says so at the value's line and column,
# before any node starts (nodes_test.cpp checks the message).
nodes:
  frames: {type: synthetic_frames, params: {count: 1}}
  undistort:
    type: undistort
    params: {alpha: 0.5, interpolation: cubic, calibration: calib/camera.yaml}
edges:
  - frames.image -> undistort.image
