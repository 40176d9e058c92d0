# expect: FILE:3:15: error: node 'src': unknown node type 'countr' (did you mean 'counter'?)
nodes:
  src: {type: countr}
  sink: {type: record}
edges:
  - src.value -> sink.in
