# expect: <command line>: error: --set 'src.count=many': node 'src': parameter 'count' expects int, got 'many'
# set: src.count=many
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value -> sink.in
