# expect: FILE:4:5: error: malformed YAML: end of map not found (check the indentation)
nodes:
  src: {type: counter}
    sink: {type: record}
edges:
  - src.value -> sink.in
