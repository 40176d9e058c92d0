# expect: GRAPHS/fragments/bad_cell.yaml:3:18: error: node 'camera': unknown node type 'countr' (did you mean 'counter'?)
include: [../fragments/bad_cell.yaml]
nodes:
  sink: {type: record}
edges:
  - camera.value -> sink.in
