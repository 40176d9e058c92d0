# expect: FILE:2:16: error: max_in_flight must be an integer >= 1, got '0'
max_in_flight: 0
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value -> sink.in
