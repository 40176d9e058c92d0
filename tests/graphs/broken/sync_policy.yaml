# expect: FILE:5:35: error: node 'add': unknown sync policy 'nearst' (did you mean 'nearest'?); use exact, nearest or latest
nodes:
  a: {type: counter}
  b: {type: counter}
  add: {type: sum, sync: {policy: nearst, tolerance_ms: 5}}
  sink: {type: record}
edges:
  - a.value -> add.a
  - b.value -> add.b
  - add.out -> sink.in
