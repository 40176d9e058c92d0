# expect: FILE:7:1: error: key 'edges' is given twice (first at FILE:5:1)
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value -> sink.in
edges:
  - src.value -> sink.in
