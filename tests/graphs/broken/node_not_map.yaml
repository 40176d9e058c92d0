# expect: FILE:3:8: error: node 'src': expected a map like {type: TYPE, params: {...}}, got 'counter' (write {type: counter})
nodes:
  src: counter
  sink: {type: record}
edges:
  - src.value -> sink.in
