# expect: FILE:6:9: error: edge 'src.count -> sink.in': node 'src' (type 'counter') has no output 'count' (outputs: value)
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.count -> sink.in
