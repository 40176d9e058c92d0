# expect: FILE:3:43: error: node 'src': parameter 'start_ns' = 99999999999999999999 is too large for int
nodes:
  src: {type: counter, params: {start_ns: 99999999999999999999}}
  sink: {type: record}
edges:
  - src.value -> sink.in
