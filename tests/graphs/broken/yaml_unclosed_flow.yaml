# expect: FILE:4:3: error: malformed YAML: end of map flow not found; the '{' at 3:8 is never closed
nodes:
  src: {type: counter, params: {count: 3}
  sink: {type: record}
edges:
  - src.value -> sink.in
