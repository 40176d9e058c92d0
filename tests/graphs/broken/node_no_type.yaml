# expect: FILE:3:3: error: node 'src' has no 'type'
nodes:
  src: {params: {count: 3}}
  sink: {type: record}
edges:
  - src.value -> sink.in
