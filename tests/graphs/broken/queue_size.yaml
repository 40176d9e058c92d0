# expect: FILE:6:43: error: edge 'src.value -> sink.in': queue must be an integer in [1, 1000000], got '0'
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - {from: src.value, to: sink.in, queue: 0}
