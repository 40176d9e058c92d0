# expect: FILE:4:3: error: invalid node name 'my-sink': use letters, digits and '_' (not starting with a digit)
nodes:
  src: {type: counter}
  my-sink: {type: record}
edges:
  - src.value -> my-sink.in
