# expect: FILE:11:14: error: frame 'rpy' must be a list of 3 numbers [roll, pitch, yaw]: element 1: expects double, got 'pi'
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value -> sink.in
frames:
  - parent: world
    child: base_link
    translation: [0, 0, 0.775]
    rpy: [0, pi, 0]
