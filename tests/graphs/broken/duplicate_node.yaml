# expect: FILE:5:3: error: duplicate node name 'src' (first declared at FILE:3:3)
nodes:
  src: {type: counter}
  sink: {type: record}
  src: {type: counter, params: {count: 5}}
edges:
  - src.value -> sink.in
