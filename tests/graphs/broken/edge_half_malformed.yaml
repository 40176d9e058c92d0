# expect: FILE:7:5: error: edge 'src -> sink.in': expected 'node.port' before '->', got 'src'
# expect: FILE:8:27: error: edge 'src.value -> sink': 'to' must be 'node.port', got 'sink'
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src -> sink.in
  - {from: src.value, to: sink}
