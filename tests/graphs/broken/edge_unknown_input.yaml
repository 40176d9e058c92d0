# expect: FILE:6:23: error: edge 'src.value -> sink.input': node 'sink' (type 'record') has no input 'input' (inputs: in)
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value -> sink.input
