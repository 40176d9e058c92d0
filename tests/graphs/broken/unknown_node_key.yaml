# expect: FILE:3:24: error: node 'src': unknown key 'parms' (did you mean 'params'?); allowed: type, params, on_error, sync, process
nodes:
  src: {type: counter, parms: {count: 3}}
  sink: {type: record}
edges:
  - src.value -> sink.in
