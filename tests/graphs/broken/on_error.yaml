# expect: FILE:4:34: error: node 'sink': on_error must be 'stop' or 'skip', got 'ignore'
nodes:
  src: {type: counter}
  sink: {type: record, on_error: ignore}
edges:
  - src.value -> sink.in
