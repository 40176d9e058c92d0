# expect: FILE:6:5: error: edge 'src.value => sink.in' is malformed: expected 'node.port -> node.port'
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value => sink.in
