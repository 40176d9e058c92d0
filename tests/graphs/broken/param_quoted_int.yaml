# expect: FILE:3:41: error: node 'src': parameter 'count' expects int, got the quoted string "3" (remove the quotes)
nodes:
  src: {type: counter, params: {count: "3"}}
  sink: {type: record}
edges:
  - src.value -> sink.in
