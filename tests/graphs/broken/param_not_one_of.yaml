# expect: FILE:4:62: error: node 'blur': parameter 'mode' = 'fsat' is not one of: fast, accurate (did you mean 'fast'?)
nodes:
  src: {type: counter}
  blur: {type: configurable, params: {model: cube.yml, mode: fsat}}
  sink: {type: record}
  debug: {type: record}
edges:
  - src.value -> blur.in
  - blur.out -> sink.in
  - blur.debug -> debug.in
