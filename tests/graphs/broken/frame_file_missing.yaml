# expect: FILE:8:42: error: frame file 'calib/hand_eye.yml' not found (looked for GRAPHS/broken/calib/hand_eye.yml)
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value -> sink.in
frames:
  - {parent: tool0, child: camera, file: calib/hand_eye.yml}
