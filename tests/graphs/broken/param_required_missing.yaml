# expect: FILE:4:3: error: node 'blur': required parameter 'model' (string) is not set
nodes:
  src: {type: counter}
  blur: {type: configurable, params: {kernel: 7}}
  sink: {type: record}
  debug: {type: record}
edges:
  - src.value -> blur.in
  - blur.out -> sink.in
  - blur.debug -> debug.in
