# expect: FILE:4:3: error: node 'add': required input 'b' (long) is not connected
nodes:
  a: {type: counter}
  add: {type: sum}
  sink: {type: record}
edges:
  - a.value -> add.a
  - add.out -> sink.in
