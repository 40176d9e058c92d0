# expect: FILE:4:38: error: node 'blur': 'params' must be a map of parameter name to value, got a list
nodes:
  src: {type: counter}
  blur: {type: configurable, params: [model, cube.yml]}
  sink: {type: record}
  debug: {type: record}
edges:
  - src.value -> blur.in
  - blur.out -> sink.in
  - blur.debug -> debug.in
