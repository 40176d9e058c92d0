# expect: FILE:4:15: error: node 'src': 'type' must be a node type name, got a list
# expect: FILE:5:3: error: node 'sink': expected a map like {type: TYPE, params: {...}}, got nothing
nodes:
  src: {type: [counter]}
  sink:
  other: {type: record}
edges:
  - src.value -> other.in
