# expect: FILE:5:52: error: node 'add': sync primary 'c0' is not an input (inputs: a, b, c)
nodes:
  a: {type: counter}
  b: {type: counter}
  add: {type: sum, sync: {policy: latest, primary: c0}}
  sink: {type: record}
edges:
  - a.value -> add.a
  - b.value -> add.b
  - add.out -> sink.in
