# expect: FILE:6:44: error: edge 'src.value -> sink.in': unknown queue policy 'lastest' (did you mean 'latest'?); use 'block' or 'latest'
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - {from: src.value, to: sink.in, policy: lastest}
