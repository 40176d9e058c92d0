# expect: FILE:3:40: error: node 'src': parameter 'count' expects int, got 'ten'
nodes:
  src: {type: counter, params: {count: ten}}
  sink: {type: record}
edges:
  - src.value -> sink.in
