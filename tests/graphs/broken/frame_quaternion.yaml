# expect: FILE:8:79: error: frame 'quaternion' must be a list of 4 numbers [x, y, z, w], got 3
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value -> sink.in
frames:
  - {parent: world, child: base_link, translation: [0, 0, 0.775], quaternion: [0, 0, 1]}
