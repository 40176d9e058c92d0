# expect: <command line>: error: --set 'src.cont=5': node 'src': unknown parameter 'cont' for type 'counter' (did you mean 'count'?)
# set: src.cont=5
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value -> sink.in
