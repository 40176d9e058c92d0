# expect: FILE:8:15: error: node 'blur': parameter 'kernel' = 500 is out of range [1, 99]
nodes:
  src: {type: counter}
  blur:
    type: configurable
    params:
      model: cube.yml
      kernel: 500
  sink: {type: record}
  debug: {type: record}
edges:
  - src.value -> blur.in
  - blur.out -> sink.in
  - blur.debug -> debug.in
