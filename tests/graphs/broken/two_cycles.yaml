# expect: FILE:13:5: error: cycle without a back edge: a1 -> a2 -> a1 (mark the edge that carries a value to the next frame with 'back_edge: true')
# expect: FILE:16:5: error: cycle without a back edge: b1 -> b2 -> b1 (mark the edge that carries a value to the next frame with 'back_edge: true')
nodes:
  src: {type: counter}
  a1: {type: sum}
  a2: {type: affine}
  b1: {type: sum}
  b2: {type: affine}
  sink: {type: record}
edges:
  - src.value -> a1.a
  - a1.out -> a2.in
  - a2.out -> a1.b
  - a1.out -> b1.a
  - b1.out -> b2.in
  - b2.out -> b1.b
  - b1.out -> sink.in
