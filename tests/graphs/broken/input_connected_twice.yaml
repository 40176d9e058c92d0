# expect: FILE:8:5: error: edge 'b.value -> sink.in': input 'sink.in' is already connected by 'a.value -> sink.in' (FILE:7:5)
nodes:
  a: {type: counter}
  b: {type: counter}
  sink: {type: record}
edges:
  - a.value -> sink.in
  - b.value -> sink.in
