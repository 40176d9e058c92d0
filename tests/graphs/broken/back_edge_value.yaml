# expect: FILE:9:50: error: edge 'acc.out -> acc.previous': back_edge must be true or false, got 'maybe'
nodes:
  src: {type: counter}
  acc: {type: accumulate}
  sink: {type: record}
edges:
  - src.value -> acc.in
  - acc.out -> sink.in
  - {from: acc.out, to: acc.previous, back_edge: maybe}
