# expect: FILE:10:5: error: cycle without a back edge: add -> scale -> add (mark the edge that carries a value to the next frame with 'back_edge: true')
nodes:
  src: {type: counter}
  add: {type: sum}
  scale: {type: affine, params: {factor: 2}}
  sink: {type: record}
edges:
  - src.value -> add.a
  - add.out -> scale.in
  - scale.out -> add.b
  - add.out -> sink.in
