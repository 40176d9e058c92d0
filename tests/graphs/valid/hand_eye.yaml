# A frame read from an OpenCV FileStorage calibration file (a 4x4 matrix named T).
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value -> sink.in
frames:
  - {parent: tool0, child: camera, file: calib/hand_eye.yml}
