# expect: FILE:6:3: error: node 'counts': none of its inputs is connected (inputs: x, y)
graph: inputs_none_connected
nodes:
  src: {type: counter}
  rec: {type: record}
  counts: {type: maybe}
edges:
  - src.value -> rec.in
