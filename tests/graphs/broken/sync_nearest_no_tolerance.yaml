# expect: FILE:5:35: error: node 'add': sync 'nearest' needs tolerance_ms (the largest time difference to accept)
nodes:
  a: {type: counter}
  b: {type: counter}
  add: {type: sum, sync: {policy: nearest}}
  sink: {type: record}
edges:
  - a.value -> add.a
  - b.value -> add.b
  - add.out -> sink.in
