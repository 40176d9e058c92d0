# expect: FILE:6:18: error: edge 'src.value -> snk.in': unknown node 'snk' (did you mean 'sink'?)
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value -> snk.in
