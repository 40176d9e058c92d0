# expect: FILE:3:33: error: node 'src': unknown parameter 'cuont' for type 'counter' (did you mean 'count'?)
nodes:
  src: {type: counter, params: {cuont: 3}}
  sink: {type: record}
edges:
  - src.value -> sink.in
