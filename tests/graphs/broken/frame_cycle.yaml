# expect: FILE:10:29: error: frame: adding 'camera' -> 'world' would close a cycle
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value -> sink.in
frames:
  - {parent: world, child: base_link, translation: [0, 0, 0.775]}
  - {parent: base_link, child: camera, rpy: [0, 3.1416, 0]}
  - {parent: camera, child: world}
